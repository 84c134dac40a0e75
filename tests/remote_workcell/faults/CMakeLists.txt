tp_gtest(tp_faults_tests SOURCES fault_injector_test.cpp DEPS tp_faults LABELS unit)
