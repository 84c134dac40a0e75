tp_gtest(tp_supervisor_tests SOURCES supervisor_test.cpp run_summary_test.cpp DEPS tp_supervisor tp_lang LABELS unit)
