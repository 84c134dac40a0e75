# The Bullet workcell: arm, compliant wrist, gripper and the true objects.
tp_gtest(tp_sim_tests SOURCES sim_test.cpp DEPS tp_sim tp_control tp_scenario tp_robot tp_config tp_geometry LABELS unit)
tp_benchmark(tp_workcell_bench SOURCES workcell_bench.cpp DEPS tp_sim tp_control tp_scenario tp_robot)
