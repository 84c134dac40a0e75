tp_gtest(tp_run_tests SOURCES run_test.cpp DEPS tp_run LABELS unit)
tp_gtest(tp_live_tests SOURCES live_test.cpp DEPS tp_run tp_station_app tp_scenario tp_link tp_workcell_app tp_time LABELS unit)
