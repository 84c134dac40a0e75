#include "common/robot/robot_model.h"

#include "common/config/config.h"
#include "common/geometry/rpy.h"

#include <stdexcept>

namespace teleprog::robot {
namespace {

// A list node of exactly `count` elements; fails at the node otherwise.
void require_list_of(const config::Node& node, std::size_t count, const std::string& what) {
  if (!node.is_sequence()) node.fail("expected a list of " + what);
  if (node.size() != count) {
    node.fail("expected " + std::to_string(count) + " " + what + ", found " +
              std::to_string(node.size()));
  }
}

std::vector<double> numbers(const config::Node& node, std::size_t count) {
  const auto values = node.as<std::vector<double>>();
  if (values.size() != count) {
    node.fail("expected a list of " + std::to_string(count) + " numbers, found " +
              std::to_string(values.size()));
  }
  return values;
}

void check_joint_number(const config::Node& row, std::size_t index) {
  const config::Node joint = row["joint"];
  const int number = joint.as<int>();
  if (number != static_cast<int>(index) + 1) {
    joint.fail("expected joint " + std::to_string(index + 1) + " in this row, found " +
               std::to_string(number));
  }
}

geometry::Pose pose_from(const config::Node& node) {
  node.check_keys({"xyz", "rpy"});
  const geometry::Vector3 xyz = node.optional<Eigen::Vector3d>("xyz", Eigen::Vector3d::Zero());
  const geometry::Vector3 rpy = node.optional<Eigen::Vector3d>("rpy", Eigen::Vector3d::Zero());
  return geometry::make_pose_rpy(xyz, rpy);
}

}  // namespace

const Joints& RobotModel::configuration(const std::string& config_name) const {
  for (const auto& named : named_configurations) {
    if (named.name == config_name) return named.q;
  }
  std::string known;
  for (const auto& named : named_configurations) known += (known.empty() ? "" : ", ") + named.name;
  throw std::out_of_range("robot '" + name + "' has no configuration '" + config_name +
                          "' (known: " + known + ")");
}

bool RobotModel::has_configuration(const std::string& config_name) const {
  for (const auto& named : named_configurations) {
    if (named.name == config_name) return true;
  }
  return false;
}

RobotModel robot_model_from_node(const config::Node& root) {
  root.check_keys({"name", "dh", "joint_limits_rad", "named_configurations_rad", "links", "base",
                   "tool"});
  RobotModel model;
  model.name = root.optional<std::string>("name", "puma560");
  model.source = root.file();

  const config::Node dh = root["dh"];
  require_list_of(dh, kJointCount, "DH rows");
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const config::Node row = dh.at(i);
    row.check_keys({"joint", "d", "a", "alpha", "offset"});
    check_joint_number(row, i);
    model.dh[i].d_m = row.required<double>("d");
    model.dh[i].a_m = row.required<double>("a");
    model.dh[i].alpha_rad = row.required<double>("alpha");
    model.dh[i].offset_rad = row.optional<double>("offset", 0.0);
  }

  const config::Node limits = root["joint_limits_rad"];
  require_list_of(limits, kJointCount, "joint limit pairs [lower, upper]");
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const config::Node pair = limits.at(i);
    const auto values = numbers(pair, 2);
    if (!(values[0] < values[1])) {
      pair.fail("expected lower < upper, found [" + std::to_string(values[0]) + ", " +
                std::to_string(values[1]) + "]");
    }
    model.limits[i] = {values[0], values[1]};
  }

  if (root.has("named_configurations_rad")) {
    const config::Node named = root["named_configurations_rad"];
    for (const auto& key : named.keys()) {
      const auto values = numbers(named[key], kJointCount);
      NamedConfiguration entry;
      entry.name = key;
      for (int j = 0; j < kJointCount; ++j) entry.q(j) = values[static_cast<std::size_t>(j)];
      model.named_configurations.push_back(entry);
    }
  }

  const config::Node links = root["links"];
  require_list_of(links, kJointCount, "link rows");
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const config::Node row = links.at(i);
    row.check_keys({"joint", "mass", "com", "inertia_xx_yy_zz_xy_yz_xz", "motor_inertia_Jm",
                    "gear_ratio_G", "viscous_friction_B", "coulomb_friction_plus_minus"});
    check_joint_number(row, i);
    LinkInertia& link = model.links[i];
    link.mass_kg = config::required_non_negative(row, "mass");
    link.p_LoCm_L = row.required<Eigen::Vector3d>("com");
    const auto inertia = numbers(row["inertia_xx_yy_zz_xy_yz_xz"], 6);
    const double xx = inertia[0], yy = inertia[1], zz = inertia[2];
    const double xy = inertia[3], yz = inertia[4], xz = inertia[5];
    link.I_Cm_L << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    link.motor_inertia_kgm2 = config::required_non_negative(row, "motor_inertia_Jm");
    link.gear_ratio = row.required<double>("gear_ratio_G");
    if (link.gear_ratio == 0.0) row["gear_ratio_G"].fail("expected a non-zero gear ratio");
    link.viscous_friction_Nms_per_rad = config::required_non_negative(row, "viscous_friction_B");
    const auto coulomb = numbers(row["coulomb_friction_plus_minus"], 2);
    link.coulomb_friction_plus_Nm = coulomb[0];
    link.coulomb_friction_minus_Nm = coulomb[1];
  }

  if (root.has("base")) model.X_WB = pose_from(root["base"]);
  if (root.has("tool")) model.X_6T = pose_from(root["tool"]);
  return model;
}

RobotModel load_robot_model(const std::string& path) {
  const config::Document doc = config::load_file(path);
  return robot_model_from_node(doc.root());
}

}  // namespace teleprog::robot
