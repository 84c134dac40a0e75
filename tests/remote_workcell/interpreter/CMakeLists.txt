tp_gtest(tp_interpreter_tests SOURCES interpreter_test.cpp insert_procedure_test.cpp
  DEPS tp_interpreter tp_lang LABELS unit)
