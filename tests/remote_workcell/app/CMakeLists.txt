tp_gtest(tp_workcell_app_tests SOURCES workcell_runner_test.cpp insert_test.cpp link_safety_test.cpp
  DEPS tp_workcell_app tp_sim tp_lang tp_scenario LABELS unit)
