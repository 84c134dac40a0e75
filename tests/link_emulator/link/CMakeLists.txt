tp_gtest(tp_link_tests
  SOURCES channel_test.cpp in_memory_link_test.cpp stats_test.cpp
  DEPS tp_link tp_config tp_transport tp_time
  LABELS unit)
tp_benchmark(tp_link_bench SOURCES link_bench.cpp DEPS tp_link)
