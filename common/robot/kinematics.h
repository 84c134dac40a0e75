#pragma once
// Kinematics of the 6R slave (standard DH, see robot_model.h): forward kinematics of every link
// frame, the closed-form inverse kinematics of the PUMA 560 with all 8 branches, the geometric
// Jacobian and singularity measures.
//
// Inverse kinematics (Paul & Zhang 1986; the approach of Corke's ikine6s) generalised to the
// model's actual d/a values: spherical wrist (a4 = a5 = a6 = d5 = 0), shoulder offset d2 + d3
// along the joint 2 axis, forearm offset a3, forearm length d4, flange offset d6 along z6.
// With theta_i = q_i + offset_i, the wrist centre p_w (origin of frames 4 and 5) is
//   p_w = Rz(theta1) * (r, -(d2 + d3), 0) + (0, 0, d1 + z),
//   r = a2 cos(th2) + L3 cos(th2 + th3 + beta),  z = a2 sin(th2) + L3 sin(th2 + th3 + beta),
//   L3 = sqrt(a3^2 + d4^2), beta = atan2(d4, a3),
// and the wrist rotation is R_36 = Rz(th4) Ry(-th5) Rz(th6).
//
// Branch codes: three letters, arm | elbow | wrist:
//   'r' right arm: r >= 0 (the wrist centre lies on the +x1 side of the joint 1 axis);  'l': r < 0.
//   'u' elbow up: the elbow (joint 3 axis) lies above the shoulder-to-wrist-centre line, i.e.
//       sign(r) * sin(th3 + beta) < 0;  'd' elbow down otherwise.
//   'n' wrist not flipped: sin(th5) >= 0;  'f' flipped: sin(th5) < 0 (th4 + pi, -th5, th6 + pi).
// qz (all zero) is "rdn"; qn is "run". On a singularity the letter in question is ambiguous.

#include "common/robot/limits.h"
#include "common/robot/robot_model.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::robot {

/// The link transform X_L(i-1)Li of one DH row at joint value q [rad].
geometry::Pose link_transform(const DhRow& row, double q_rad);

/// All link frames of a configuration, in the base frame B.
struct FkResult {
  std::array<geometry::Pose, kJointCount> X_BL;  ///< X_BL[i] is link frame i+1 (L1..L6) in B
  geometry::Pose X_BT = geometry::Pose::Identity();  ///< tool: X_B6 * model.X_6T
  const geometry::Pose& X_B6() const { return X_BL[kJointCount - 1]; }
};

/// Forward kinematics (any 6R standard-DH chain). Precondition: q finite.
FkResult forward_kinematics(const RobotModel& model, const Joints& q);
/// X_B6, the flange in the base frame.
geometry::Pose flange_pose(const RobotModel& model, const Joints& q);
/// X_BT = X_B6 * X_6T, the tool in the base frame.
geometry::Pose tool_pose(const RobotModel& model, const Joints& q);

/// The 8 branch codes, in the order inverse_kinematics returns them:
/// lun luf ldn ldf run ruf rdn rdf.
const std::array<std::string, 8>& all_branches();
/// True for a 3-letter code [lr][ud][nf].
bool is_valid_branch(const std::string& code);
/// The branch code of a configuration (see the header comment). Precondition: PUMA structure.
std::string branch_of(const RobotModel& model, const Joints& q);

/// "" when the closed-form IK applies to the model, else the reason (e.g. "alpha_4 must be pi/2").
std::string check_ik_structure(const RobotModel& model);

/// Which part of the workspace boundary an unreachable pose lies beyond.
enum class Reach {
  kReachable,
  kBeyondReach,            ///< wrist centre too far from the shoulder (arm plane distance)
  kTooCloseToShoulder,     ///< wrist centre too near the shoulder
  kInsideShoulderOffset,   ///< wrist centre nearer the joint 1 axis than the offset d2 + d3
  kInvalidPose,            ///< non-finite target
};

struct IkSolution {
  Joints q = Joints::Zero();
  std::string branch;  ///< e.g. "lun" (by construction; equals branch_of(q) off singularities)
  bool within_limits = false;
  std::optional<LimitViolation> violation;  ///< first limit violated, when !within_limits
};

struct IkOptions {
  /// When set, every joint is shifted by a multiple of 2*pi to lie nearest to the reference
  /// while inside its limits (continuity for the slave), and at the wrist singularity (th5 = 0)
  /// q4 keeps the reference value. Otherwise angles are wrapped to (-pi, pi] and shifted by 2*pi
  /// only when that brings them inside their limits.
  std::optional<Joints> reference;
  /// One branch code to return only that solution; empty returns all 8.
  std::string branch;
  /// Below this |sin th5| the wrist is treated as singular (th4 fixed, th6 takes th4 + th6).
  double wrist_singular_tolerance = 1e-12;
};

struct IkResult {
  Reach reach = Reach::kInvalidPose;
  std::string message;                 ///< why not reachable ("" when reachable)
  std::vector<IkSolution> solutions;   ///< 8 (or the one asked for) when reachable, else empty
  bool reachable() const { return reach == Reach::kReachable; }
  /// The solution of branch `code`, or nullptr.
  const IkSolution* find(const std::string& code) const;
  /// Solutions within the joint limits.
  std::vector<IkSolution> within_limits() const;
};

/// Closed-form IK for the flange pose X_B6 (flange 6 in base B). Every branch solution reproduces
/// X_B6 (to round-off) whether or not it lies within the limits.
/// @throws std::invalid_argument if the model lacks the PUMA structure (check_ik_structure) or
/// options.branch is not a valid code.
IkResult inverse_kinematics(const RobotModel& model, const geometry::Pose& X_B6,
                            const IkOptions& options = {});
/// The same for a tool pose X_BT (X_B6 = X_BT * X_6T^-1).
IkResult inverse_kinematics_tool(const RobotModel& model, const geometry::Pose& X_BT,
                                 const IkOptions& options = {});

/// The branch order of the default start configurations: right arm, elbow down first.
inline constexpr const char* kStartBranchOrder[] = {"rdn", "run", "lun", "ldn", "ruf", "luf", "rdf", "ldf"};

/// The configuration within the joint limits for the flange at X_W6 (world frame, via model.X_WB):
/// the one on the branch of `near` when given and within the limits, else the first branch of
/// kStartBranchOrder within them; joints unwrapped next to `near` when given (joints 4 and 6 span
/// more than 2 pi). Nothing when no branch reaches it within the limits.
std::optional<Joints> configuration_within_limits(const RobotModel& model, const geometry::Pose& X_W6,
                                                  const std::optional<Joints>& near = std::nullopt);

/// The flange-down joint configuration (R_W6 = diag(1, -1, -1)) with the flange origin at p_W (world
/// frame, via model.X_WB): the first branch of kStartBranchOrder within the joint limits. The
/// workcell's and the station's default start.
/// @throws std::invalid_argument naming the pose when no branch reaches it within the limits.
Joints flange_down_configuration(const RobotModel& model, const geometry::Vector3& p_W);

/// Where the flange origin starts, in the base frame, when a scenario gives no
/// initial_configuration: in front of the robot, clear of a table top at the base height. The
/// workcell's default start and the station's model of it.
geometry::Vector3 default_start_p_BoFo_B();
/// The flange pointing down (R_W6 = diag(1, -1, -1)) at X_WB * default_start_p_BoFo_B(), in W.
geometry::Pose default_start_X_W6(const RobotModel& model);
/// flange_down_configuration at default_start_X_W6. @throws std::invalid_argument as it does.
Joints default_start_configuration(const RobotModel& model);

/// Point whose velocity the Jacobian maps.
enum class JacobianPoint { kFlange, kTool };

/// Geometric Jacobian in the base frame B, 6x6: rows 0-2 linear velocity v_B of the point
/// (flange origin or tool origin) [m/s], rows 3-5 angular velocity w_B [rad/s]; column i is joint
/// i+1:  J_i = [z_{i-1} x (p - o_{i-1}); z_{i-1}].
geometry::Matrix6 jacobian(const RobotModel& model, const Joints& q,
                           JacobianPoint point = JacobianPoint::kFlange);

/// Singularity measures of a configuration.
struct SingularityMeasure {
  /// Yoshikawa manipulability w = sqrt(det(J J^T)) = |det J| of the flange Jacobian (mixed units:
  /// m^3 for the PUMA; compare only configurations of the same robot).
  double manipulability = 0.0;
  double min_singular_value = 0.0;  ///< smallest singular value of the flange Jacobian
  double condition_number = 0.0;    ///< sigma_max / sigma_min (infinity when singular)
  /// Named proximities, each 0 exactly on that singularity:
  double shoulder = 0.0;  ///< |r| / (a2 + L3): wrist centre on the shoulder-offset cylinder
  double elbow = 0.0;     ///< |sin(th3 + beta)|: forearm aligned with the upper arm (stretch/fold)
  double wrist = 0.0;     ///< |sin(th5)|: joint 4 and 6 axes aligned
  /// "shoulder", "elbow" or "wrist": the smallest proximity below the threshold; "" if none.
  std::string nearest;
};

/// Precondition: PUMA structure (the named proximities use it).
SingularityMeasure singularity_measure(const RobotModel& model, const Joints& q,
                                       double proximity_threshold = 0.05);

/// Only the named proximities (shoulder, elbow, wrist, nearest) without the SVD: about 20x
/// cheaper; manipulability, min_singular_value and condition_number are left 0.
SingularityMeasure singularity_proximity(const RobotModel& model, const Joints& q,
                                         double proximity_threshold = 0.05);

/// Angle wrapped to (-pi, pi].
double wrap_to_pi(double angle_rad);

}  // namespace teleprog::robot
