# The scenario schema both sites load (common/scenario).
tp_gtest(tp_scenario_tests SOURCES scenario_test.cpp DEPS tp_scenario tp_robot tp_config tp_geometry LABELS unit)
