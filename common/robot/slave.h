#pragma once
// The kinematic slave of the operator's simulation (seed §5.1-5.2): one step from the current
// joint vector towards a desired flange pose, refusing any motion that would leave the joint
// limits or the workspace, and saying which joint or limit.

#include "common/robot/kinematics.h"

#include <limits>
#include <optional>
#include <string>

namespace teleprog::robot {

enum class SlaveStatus {
  kOk,                  ///< q moved; the pose is reached to the tolerances (with
                        ///< kDampedLeastSquares only approximately near singularities: see
                        ///< position_error_m / rotation_error_rad)
  kRefusedJointLimit,   ///< the solution on the current branch leaves a joint limit
  kRefusedWorkspace,    ///< the target is outside the workspace (no IK solution)
  kRefusedJointStep,    ///< a joint would move more than max_joint_step_rad in one step
  kRefusedInvalid,      ///< non-finite input or current q itself outside the limits
};

const char* to_string(SlaveStatus status);

enum class SlaveMethod {
  kAuto,               ///< DLS for small displacements, analytic otherwise or when DLS stalls
  kAnalytic,           ///< closed-form IK on the current branch
  kDampedLeastSquares, ///< iterated damped-least-squares Jacobian steps
};

const char* to_string(SlaveMethod method);

struct SlaveOptions {
  SlaveMethod method = SlaveMethod::kAuto;
  /// kAuto uses DLS when the flange displacement is below both of these.
  double small_translation_m = 0.005;
  double small_rotation_rad = 0.02;
  /// Adaptive damping: lambda^2 = (1 - (sigma_min / singular_region)^2) * max_damping^2 when the
  /// smallest singular value is below singular_region, else 0 (Nakamura / Maciejewski).
  double dls_max_damping = 0.02;
  double dls_singular_region = 0.02;
  int dls_max_iterations = 20;
  /// The pose counts as reached within these (both methods).
  double position_tolerance_m = 1e-9;
  double rotation_tolerance_rad = 1e-9;
  /// A branch letter whose proximity (SingularityMeasure shoulder/elbow/wrist) is below this at the
  /// current q may change: the analytic step then takes the nearest of those solutions.
  double branch_ambiguity = 1e-3;
  /// Largest motion of any joint in one step; infinity accepts any.
  double max_joint_step_rad = std::numeric_limits<double>::infinity();
};

struct SlaveStepResult {
  SlaveStatus status = SlaveStatus::kRefusedInvalid;
  Joints q = Joints::Zero();  ///< the new joint vector; equals the current one when refused
  std::string message;        ///< "" when kOk; otherwise names the joint/limit or the reason
  std::optional<LimitViolation> violation;  ///< for kRefusedJointLimit
  std::string branch;                       ///< branch code of q
  SlaveMethod method_used = SlaveMethod::kAnalytic;
  double position_error_m = 0.0;  ///< |p_target - p(q)| of the returned q
  double rotation_error_rad = 0.0;
  bool ok() const { return status == SlaveStatus::kOk; }
};

/// One slave step: from q_current (within limits) towards the flange pose X_B6_target (flange 6
/// in base B). Never throws for bad targets: refusals come back as a status and a message.
/// @throws std::invalid_argument if the model lacks the PUMA structure.
SlaveStepResult slave_step(const RobotModel& model, const Joints& q_current,
                           const geometry::Pose& X_B6_target, const SlaveOptions& options = {});

/// The same for a tool target X_BT (X_B6 = X_BT * X_6T^-1).
SlaveStepResult slave_step_tool(const RobotModel& model, const Joints& q_current,
                                const geometry::Pose& X_BT_target,
                                const SlaveOptions& options = {});

/// Pose error of the flange at q against X_B6_target, base frame: rows 0-2 p_target - p [m],
/// rows 3-5 the rotation vector of R_target * R^T [rad].
geometry::Vector6 flange_pose_error(const RobotModel& model, const Joints& q,
                                    const geometry::Pose& X_B6_target);

}  // namespace teleprog::robot
