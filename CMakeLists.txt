cmake_minimum_required(VERSION 3.20)
project(teleprog VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the haptic and control loops are only meaningful optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(TELEPROG_BUILD_TESTS "Build the unit and integration tests" ON)
option(TELEPROG_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(TELEPROG_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; tests/fuzz, scripts/fuzz)" OFF)

# Fuzzing: every target of this build is instrumented for libFuzzer's coverage and checked by
# AddressSanitizer and UndefinedBehaviorSanitizer; the harnesses link the fuzzer's main.
if(TELEPROG_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TELEPROG_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # -O1 (what the sanitizers recommend; compiles far faster than -O3) with assertions on, so a
  # broken invariant is a finding too.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -O1 -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TeleprogTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
if(TELEPROG_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(TELEPROG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Libraries, in dependency order (docs/architecture.md §3; dependencies point one way only).
add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(link_emulator)
add_subdirectory(operator_station)
add_subdirectory(remote_workcell)
add_subdirectory(tools)
add_subdirectory(web)

if(TELEPROG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(TELEPROG_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
