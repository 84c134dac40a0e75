# Joint servo, dynamics (RNE) and the hybrid force/position controller. No Bullet.
tp_library(tp_control
  SOURCES dynamics.cpp servo.cpp hybrid_controller.cpp
  PUBLIC_DEPS tp_robot tp_scenario tp_geometry Eigen3::Eigen)
