tp_gtest(tp_trajectory_tests SOURCES trajectory_filter_test.cpp DEPS tp_trajectory LABELS unit)
tp_benchmark(trajectory_bench SOURCES trajectory_bench.cpp DEPS tp_trajectory)
