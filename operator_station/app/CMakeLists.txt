tp_library(tp_station_app SOURCES link_check.cpp program_session.cpp live_session.cpp report.cpp arm_guard.cpp
  PUBLIC_DEPS tp_transport tp_supervisor tp_lang tp_operator tp_cmdgen tp_world tp_filter tp_master
    tp_scenario
  PRIVATE_DEPS tp_slave tp_robot tp_log nlohmann_json::nlohmann_json)
tp_executable(operator_station SOURCES main.cpp
  DEPS tp_station_app tp_cmdgen tp_link tp_dds tp_runtime tp_time tp_log tp_lang
       nlohmann_json::nlohmann_json CLI11::CLI11)
