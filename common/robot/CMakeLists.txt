# The slave robot model (PUMA 560): DH model from YAML, kinematics, limits, geometry, kinematic slave.
tp_library(tp_robot
  SOURCES robot_model.cpp kinematics.cpp limits.cpp geometry.cpp slave.cpp
  PUBLIC_DEPS tp_geometry Eigen3::Eigen
  PRIVATE_DEPS tp_config)
