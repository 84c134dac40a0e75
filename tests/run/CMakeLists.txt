tp_gtest(tp_run_tests SOURCES run_test.cpp DEPS tp_run LABELS unit)
