#include "operator_station/slave/slave_scenario.h"

#include "common/robot/kinematics.h"
#include "common/robot/limits.h"

#include <cmath>
#include <fstream>

namespace teleprog::slave {


RobotSection parse_robot_section(const config::Node& robot, const std::string& base_dir,
                                 const robot::GripperParams& gripper) {
  return scenario::parse_robot_section(robot, base_dir, gripper.max_opening_m);
}

SlaveScenario load_slave_scenario(const std::string& scenario_path,
                                  const robot::GripperParams& gripper) {
  const config::Document doc = config::load_file(scenario_path);
  const auto slash = scenario_path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : scenario_path.substr(0, slash);
  SlaveScenario s;
  s.scene = world::load_scene(doc.root()["scene"], dir);
  if (doc.root().has("robot")) s.robot = parse_robot_section(doc.root()["robot"], dir, gripper);
  return s;
}

std::unique_ptr<VirtualSlave> make_virtual_slave(const SlaveScenario& scenario, SlaveParams params,
                                                 const std::string& default_robot_file) {
  robot::RobotModel model;
  Joints q0 = Joints::Zero();
  if (scenario.robot) {
    model = scenario.robot->model;
    q0 = scenario.robot->q0;
    if (scenario.robot->gripper_opening_m) params.initial_opening_m = *scenario.robot->gripper_opening_m;
  } else {
    model = robot::load_robot_model(default_robot_file);
    if (model.has_configuration("qz")) q0 = model.configuration("qz");
  }
  return std::make_unique<VirtualSlave>(scenario.scene, std::move(model), q0, params);
}

}  // namespace teleprog::slave
