# The station session: the arm guard behind the tool and the session driven through its API.
tp_gtest(tp_session_tests SOURCES arm_guard_test.cpp rollback_points_test.cpp station_session_test.cpp
  task_dialogue_test.cpp
  DEPS tp_session tp_slave tp_scenario tp_lang tp_master tp_robot tp_world tp_geometry tp_config
  LABELS unit)
