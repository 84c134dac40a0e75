tp_library(tp_station_app SOURCES link_check.cpp PUBLIC_DEPS tp_transport)
tp_executable(operator_station SOURCES main.cpp
  DEPS tp_station_app tp_dds tp_runtime tp_time tp_log CLI11::CLI11)
