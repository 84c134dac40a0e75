# The master side: the input pipeline, device reindexing, haptic rendering, the station loop and
# its configuration.
tp_gtest(tp_master_tests
  SOURCES master_input_test.cpp device_test.cpp haptics_test.cpp station_loop_test.cpp
          loop_config_test.cpp
  DEPS tp_master tp_filter tp_world tp_geometry tp_config
  LABELS unit)
tp_benchmark(tp_station_bench SOURCES station_bench.cpp DEPS tp_master tp_filter tp_world tp_geometry)
