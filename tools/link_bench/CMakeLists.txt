tp_executable(link_bench SOURCES main.cpp DEPS tp_dds tp_runtime tp_time CLI11::CLI11)
