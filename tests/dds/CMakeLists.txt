tp_gtest(tp_dds_tests SOURCES convert_test.cpp endpoint_test.cpp
  DEPS tp_dds tp_lang tp_runtime LABELS unit)
