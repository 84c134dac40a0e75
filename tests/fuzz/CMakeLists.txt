# libFuzzer harnesses (issue 19 item 7), built only with -DTELEPROG_BUILD_FUZZERS=ON and clang
# (scripts/fuzz configures a build of its own, build-fuzz/, so the default gcc build and its CI
# time do not change). Every library they link is instrumented by the root CMakeLists.txt; each
# harness runs on its committed seed corpus (corpus/NAME/), see README.md.
function(tp_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${TELEPROG_WARNINGS} -Wno-conversion)
  target_compile_definitions(${name} PRIVATE TELEPROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND TP_FUZZERS ${name})
  set(TP_FUZZERS ${TP_FUZZERS} PARENT_SCOPE)
endfunction()

tp_fuzzer(fuzz_lang SOURCES fuzz_lang.cpp DEPS tp_lang tp_transport)
tp_fuzzer(fuzz_command_codec SOURCES fuzz_command_codec.cpp DEPS tp_lang tp_transport)
tp_fuzzer(fuzz_link_profile SOURCES fuzz_link_profile.cpp DEPS tp_link_profile tp_config)
tp_fuzzer(fuzz_scenario SOURCES fuzz_scenario.cpp DEPS tp_scenario tp_config)
# The plan parser alone (plan.cpp of tp_operator, which would pull in the whole station): it needs
# only the names of the filter modes and the world's contact types.
tp_fuzzer(fuzz_plan SOURCES fuzz_plan.cpp ${PROJECT_SOURCE_DIR}/operator_station/operator/plan.cpp
  DEPS tp_config tp_geometry tp_filter tp_world)
tp_fuzzer(fuzz_idl SOURCES fuzz_idl.cpp DEPS tp_dds tp_idl)
add_custom_target(fuzzers DEPENDS ${TP_FUZZERS})
