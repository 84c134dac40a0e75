tp_gtest(tp_lang_tests
  SOURCES parser_test.cpp printer_test.cpp validator_test.cpp wire_test.cpp fuzz_test.cpp feature_label_test.cpp
          program_file_test.cpp
  DEPS tp_lang
  LABELS unit)
