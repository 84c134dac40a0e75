tp_gtest(tp_workcell_tests
  SOURCES scenario_test.cpp dynamics_test.cpp sim_test.cpp controller_test.cpp pivot_test.cpp
  DEPS tp_sim tp_control tp_scenario tp_robot tp_config tp_geometry
  LABELS unit)
tp_benchmark(tp_workcell_bench SOURCES workcell_bench.cpp
  DEPS tp_sim tp_control tp_scenario tp_robot)
