# The station session: the arm guard behind the tool, the virtual site, the session's step API.
tp_gtest(tp_session_tests SOURCES arm_guard_test.cpp
  DEPS tp_session tp_slave tp_master tp_robot tp_world tp_geometry tp_config
  LABELS unit)
