tp_gtest(tp_dds_tests SOURCES convert_test.cpp endpoint_test.cpp security_test.cpp
  DEPS tp_dds tp_lang tp_runtime LABELS unit)

# Interoperability with a second DDS vendor (tests/idl/dds/interop).
add_subdirectory(interop)
tp_gtest(tp_dds_interop_tests SOURCES interop_test.cpp
  DEPS tp_dds tp_lang LABELS integration)
target_compile_definitions(tp_dds_interop_tests PRIVATE
  TELEPROG_CYCLONE_READER="$<TARGET_FILE:cyclone_command_reader>")
add_dependencies(tp_dds_interop_tests cyclone_command_reader)
