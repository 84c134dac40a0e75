#pragma once
// Shared by the robot tests: the shipped PUMA 560 model.

#include "common/robot/robot_model.h"

#include <string>

namespace teleprog::robot::testing {

inline std::string puma_file() {
  return std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml";
}

inline const RobotModel& puma() {
  static const RobotModel model = load_robot_model(puma_file());
  return model;
}

}  // namespace teleprog::robot::testing
