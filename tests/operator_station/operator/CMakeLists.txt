# The scripted operator: plan loading errors, tremor statistics, closed-loop runs through the
# station loop and the virtual world.
tp_gtest(tp_operator_tests
  SOURCES plan_test.cpp tremor_test.cpp scripted_operator_test.cpp human_client_test.cpp
  DEPS tp_operator tp_master tp_filter tp_world tp_config tp_geometry
  LABELS unit)
