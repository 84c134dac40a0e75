# A reader of the typed command stream built by another DDS implementation: Eclipse Cyclone DDS
# (Debian's cyclonedds-dev and cyclonedds-tools, in scripts/packages.txt), its idlc generating C
# types from idl/teleprog.idl at build time (never committed). Used by tests/idl/dds/interop_test.cpp.
find_package(CycloneDDS 0.10 REQUIRED)
enable_language(C)
idlc_generate(TARGET tp_cyclone_idl FILES ${PROJECT_SOURCE_DIR}/idl/teleprog.idl)
add_executable(cyclone_command_reader cyclone_command_reader.c)
target_link_libraries(cyclone_command_reader PRIVATE tp_cyclone_idl CycloneDDS::ddsc)
target_compile_options(cyclone_command_reader PRIVATE -Wall -Wextra)
# Not a project binary: keep it out of build/bin.
set_target_properties(cyclone_command_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
