tp_gtest(tp_slave_tests
  SOURCES virtual_slave_test.cpp
  DEPS tp_slave tp_world tp_robot tp_geometry tp_config
  LABELS unit)
tp_benchmark(tp_slave_bench SOURCES slave_bench.cpp DEPS tp_slave tp_world tp_robot tp_geometry)
