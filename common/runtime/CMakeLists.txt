tp_library(tp_runtime SOURCES runtime.cpp process.cpp PRIVATE_DEPS tp_log)
# Last-resort location of shipped configs when the executable was moved out of the build tree.
target_compile_definitions(tp_runtime PRIVATE TELEPROG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
