#pragma once
// Joint-limit and workspace checks of the simulated slave (seed §5.1: the simulated slave must
// reflect the real slave's joint range and workspace limitations, and say which one is hit).

#include "common/robot/robot_model.h"

#include <optional>
#include <string>
#include <vector>

namespace teleprog::robot {

/// A joint outside its range. joint is 1-based (1..6). message reads, e.g.,
/// "joint 3 at 2.50 rad beyond upper limit 2.356 rad" (or "joint 2 at nan rad is not finite").
struct LimitViolation {
  int joint = 0;
  double value_rad = 0.0;
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  std::string message;
};

/// The first joint (lowest index) of q outside [lower - tolerance, upper + tolerance], or nothing.
/// tolerance_rad >= 0 absorbs round-off (e.g. 1e-12 after IK).
std::optional<LimitViolation> check_joint_limits(const RobotModel& model, const Joints& q,
                                                 double tolerance_rad = 0.0);

/// Every joint of q outside its range, in joint order.
std::vector<LimitViolation> joint_limit_violations(const RobotModel& model, const Joints& q,
                                                   double tolerance_rad = 0.0);

enum class WorkspaceStatus {
  kReachable,                ///< at least one IK branch lies within the joint limits
  kBeyondReach,              ///< wrist centre farther than a2 + sqrt(a3^2 + d4^2) in the arm plane
  kTooCloseToShoulder,       ///< wrist centre nearer than |a2 - sqrt(a3^2 + d4^2)|
  kInsideShoulderOffset,     ///< wrist centre within the shoulder offset (d2 + d3) of joint 1 axis
  kNoSolutionWithinLimits,   ///< geometrically reachable, but every branch violates a limit
  kInvalidPose,              ///< non-finite pose
};

const char* to_string(WorkspaceStatus status);

struct WorkspaceCheck {
  WorkspaceStatus status = WorkspaceStatus::kInvalidPose;
  /// Human-readable reason; for kNoSolutionWithinLimits it lists each branch's first violation.
  std::string message;
  /// Branch codes (see kinematics.h) whose solution lies within the limits.
  std::vector<std::string> branches_within_limits;
  bool ok() const { return status == WorkspaceStatus::kReachable; }
};

/// Can the slave put its flange at X_B6 (flange frame 6 in base B) within its joint limits?
/// @throws std::invalid_argument if the model lacks the PUMA structure (check_ik_structure).
WorkspaceCheck check_workspace(const RobotModel& model, const geometry::Pose& X_B6);

}  // namespace teleprog::robot
