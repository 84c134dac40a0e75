tp_library(tp_link_emulator SOURCES emulator.cpp PUBLIC_DEPS tp_link tp_time)
tp_executable(link_emulator SOURCES main.cpp
  DEPS tp_link_emulator tp_link tp_dds tp_runtime tp_config tp_log CLI11::CLI11)
