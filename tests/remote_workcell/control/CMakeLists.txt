# The joint servo, dynamics and hybrid force/position controller on the simulated arm (rig.h).
tp_gtest(tp_control_tests
  SOURCES dynamics_test.cpp controller_test.cpp pivot_test.cpp
  DEPS tp_sim tp_control tp_scenario tp_robot tp_config tp_geometry
  LABELS unit)
