#pragma once
// The slave robot's model (PUMA 560 by default): standard Denavit-Hartenberg rows, joint limits,
// named configurations, link inertial parameters, base and tool transforms. Loaded from YAML
// (configs/robots/puma560.yaml) with errors that name file:line:field.
//
// Frames: W world, B robot base (DH frame 0), L1..L6 the DH link frames (frame i is fixed to link
// i; L6 is the flange "6"), T the tool. Link transform (standard DH):
//   X_L(i-1)Li = Rz(q_i + offset_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i).
// Units: metres, radians, kilograms, kg*m^2.

#include "common/geometry/pose.h"

#include <array>
#include <string>
#include <vector>

namespace teleprog::config {
class Node;
}

namespace teleprog::robot {

constexpr int kJointCount = 6;

/// Joint vector q [rad], q(0) is joint 1.
using Joints = Eigen::Matrix<double, 6, 1>;

/// One standard DH row: A_i = Rz(q_i + offset) Tz(d) Tx(a) Rx(alpha).
struct DhRow {
  double d_m = 0.0;
  double a_m = 0.0;
  double alpha_rad = 0.0;
  double offset_rad = 0.0;
};

/// Joint range [lower, upper] in radians (lower < upper).
struct JointLimit {
  double lower_rad = 0.0;
  double upper_rad = 0.0;
};

/// Inertial and drive parameters of link i (for the dynamic workcell simulation).
/// Inertia is about the centre of mass, in the link frame Li. Motor-side quantities: Jm, B, Tc.
struct LinkInertia {
  double mass_kg = 0.0;
  geometry::Vector3 p_LoCm_L = geometry::Vector3::Zero();  ///< centre of mass in Li [m]
  geometry::Matrix3 I_Cm_L = geometry::Matrix3::Zero();    ///< inertia about Cm in Li [kg m^2]
  double motor_inertia_kgm2 = 0.0;                         ///< Jm
  double gear_ratio = 1.0;                                 ///< G (sign gives the direction)
  double viscous_friction_Nms_per_rad = 0.0;               ///< B (motor side)
  double coulomb_friction_plus_Nm = 0.0;                   ///< Tc for positive velocity
  double coulomb_friction_minus_Nm = 0.0;                  ///< Tc for negative velocity
};

struct NamedConfiguration {
  std::string name;
  Joints q = Joints::Zero();
};

struct RobotModel {
  std::string name = "puma560";
  std::string source;  ///< file it was loaded from ("" when built in code)
  std::array<DhRow, kJointCount> dh{};
  std::array<JointLimit, kJointCount> limits{};
  std::vector<NamedConfiguration> named_configurations;  ///< in file order
  std::array<LinkInertia, kJointCount> links{};
  geometry::Pose X_WB = geometry::Pose::Identity();  ///< base B in world W
  geometry::Pose X_6T = geometry::Pose::Identity();  ///< tool T in flange 6

  /// The named configuration `name` (e.g. "qz", "qr", "qs", "qn").
  /// @throws std::out_of_range naming the configuration and the known names.
  const Joints& configuration(const std::string& config_name) const;
  bool has_configuration(const std::string& config_name) const;
};

/// Reads a robot file. Keys: dh (6 rows {joint, d, a, alpha, offset?}), joint_limits_rad (6 pairs),
/// named_configurations_rad (map name -> 6 values), links (6 rows {joint, mass, com,
/// inertia_xx_yy_zz_xy_yz_xz, motor_inertia_Jm, gear_ratio_G, viscous_friction_B,
/// coulomb_friction_plus_minus}); optional: name, base {xyz, rpy}, tool {xyz, rpy} (Paul RPY).
/// @throws config::Error "FILE:LINE:COL: FIELD: MESSAGE" for a missing, unknown or bad field.
RobotModel load_robot_model(const std::string& path);

/// The same from an already parsed node (e.g. the `robot:` section of a scenario file).
/// @throws config::Error as load_robot_model.
RobotModel robot_model_from_node(const config::Node& root);

}  // namespace teleprog::robot
