# The station's harness: the run report.
tp_gtest(tp_station_app_tests SOURCES report_test.cpp DEPS tp_station_app LABELS unit)
