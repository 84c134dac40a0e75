tp_library(tp_workcell_app SOURCES link_responder.cpp PUBLIC_DEPS tp_transport)
tp_executable(remote_workcell SOURCES main.cpp
  DEPS tp_workcell_app tp_dds tp_runtime tp_time tp_log CLI11::CLI11)
