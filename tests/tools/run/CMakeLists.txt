tp_gtest(tp_run_tests SOURCES run_test.cpp idle_jump_test.cpp DEPS tp_run LABELS unit)
tp_gtest(tp_live_tests SOURCES live_test.cpp DEPS tp_run tp_station_app tp_session tp_scenario tp_link_profile tp_workcell_app tp_dds LABELS unit)
tp_benchmark(tp_rig_bench SOURCES rig_bench.cpp DEPS tp_run tp_sweep)
tp_gtest(tp_link_stress_tests SOURCES link_stress_test.cpp
  DEPS tp_run tp_station_app tp_scenario tp_link_profile tp_workcell_app tp_dds nlohmann_json::nlohmann_json
  LABELS integration)
