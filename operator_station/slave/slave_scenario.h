#pragma once
// The scenario's `robot:` section for the virtual slave (schema: docs/scene_schema.md, "The
// robot: part"): which robot model, where its base stands in the world (X_WB), its initial joint
// configuration and gripper opening.
//
//   robot: ../../configs/robots/puma560.yaml        # form 1: a robot file (relative path)
//   robot:                                          # form 2: a robot file plus its placement
//     file: ../../configs/robots/puma560.yaml
//     base_pose: {xyz_m: [x, y, z], rpy_rad: [rx, ry, rz]}   # X_WB (overrides the file's base)
//     initial_configuration: qz        # a named configuration of the robot file, or 6 angles [rad]
//     gripper_opening_m: 0.06
//   robot: {dh: [...], joint_limits_rad: [...], ...} # form 3: an inline robot model

#include "common/config/config.h"
#include "common/scenario/scenario.h"
#include "common/robot/robot_model.h"
#include "operator_station/slave/virtual_slave.h"
#include "operator_station/world/scene.h"

#include <memory>
#include <optional>
#include <string>

namespace teleprog::slave {

using RobotSection = scenario::RobotSection;

/// Parses `robot:` (any of the three forms). Relative paths resolve against base_dir. Defaults:
/// base from the robot file (identity for puma560.yaml), configuration "qz" when the model names
/// it (else all zeros), opening from SlaveParams.
/// @throws config::Error "FILE:LINE:COL: robot.FIELD: reason" (unknown keys, unreadable file,
/// unknown configuration name, wrong count, non-finite value, configuration outside the joint
/// limits naming the joint, opening not in [0, max]).
RobotSection parse_robot_section(const config::Node& robot, const std::string& base_dir,
                                 const robot::GripperParams& gripper = {});

struct SlaveScenario {
  world::Scene scene;
  std::optional<RobotSection> robot;  ///< empty when the scenario has no `robot:` section
};

/// Loads the scenario's `scene:` and (when present) `robot:`. @throws config::Error.
SlaveScenario load_slave_scenario(const std::string& scenario_path,
                                  const robot::GripperParams& gripper = {});

/// A VirtualSlave for the scenario. Without a `robot:` section the robot file
/// `default_robot_file` is used with identity base and configuration qz.
/// @throws config::Error for file errors, std::invalid_argument as VirtualSlave's constructor.
std::unique_ptr<VirtualSlave> make_virtual_slave(const SlaveScenario& scenario,
                                                 SlaveParams params = {},
                                                 const std::string& default_robot_file = "");

}  // namespace teleprog::slave
