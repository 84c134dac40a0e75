# Operator-station kinesthetic feedback: filter modes, mode controller, master pipeline, device
# reindexing, haptic rendering, and the filter + world integration (property tests, scripted run).
tp_gtest(tp_filter_tests
  SOURCES modes_test.cpp mode_controller_test.cpp filter_world_test.cpp
  DEPS tp_filter tp_world tp_geometry
  LABELS unit)
if(TARGET tp_master)
  tp_gtest(tp_master_tests
    SOURCES master_input_test.cpp device_test.cpp haptics_test.cpp station_loop_test.cpp
            loop_config_test.cpp
    DEPS tp_master tp_filter tp_world tp_geometry tp_config
    LABELS unit)
  tp_benchmark(tp_station_bench SOURCES station_bench.cpp DEPS tp_master tp_filter tp_world tp_geometry)
endif()
