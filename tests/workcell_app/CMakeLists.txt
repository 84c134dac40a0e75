tp_gtest(tp_workcell_app_tests SOURCES workcell_runner_test.cpp
  DEPS tp_workcell_app tp_lang tp_scenario LABELS unit)
