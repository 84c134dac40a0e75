# Helpers shared by every folder: warnings for our own code, library and test registration.

set(TELEPROG_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion
    -Wno-sign-conversion)

# tp_library(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Headers are included from the source root, e.g. #include "common/geometry/rpy.h".
function(tp_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${TELEPROG_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# tp_executable(NAME SOURCES ... [DEPS ...])
function(tp_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${TELEPROG_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
endfunction()

# tp_gtest(NAME SOURCES ... [DEPS ...] [LABELS ...])
# One executable per library under test; every TEST becomes its own CTest entry.
function(tp_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${TELEPROG_WARNINGS} -Wno-conversion)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    TELEPROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TELEPROG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 300)
endfunction()

# tp_benchmark(NAME SOURCES ... [DEPS ...])
function(tp_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(TELEPROG_BUILD_BENCHMARKS)
    add_executable(${name} ${ARG_SOURCES})
    target_compile_options(${name} PRIVATE ${TELEPROG_WARNINGS} -Wno-conversion)
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
    target_compile_definitions(${name} PRIVATE TELEPROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()
