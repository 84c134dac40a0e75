# teleprog sweep: its config, its CSV, and small sweeps run end to end (the seed's Eq. 1 and 3).
tp_gtest(tp_sweep_tests SOURCES sweep_config_test.cpp results_test.cpp sweep_test.cpp
  DEPS tp_sweep tp_run tp_config nlohmann_json::nlohmann_json LABELS unit)
