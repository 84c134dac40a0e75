# tp_station_app: the station as its harnesses drive it (station_driver.h): a written program or
# the live session with its scripted operator, the link check, the run report. main.cpp wires in
# DDS (docs/architecture.md §2).
tp_library(tp_station_app SOURCES link_check.cpp program_session.cpp report.cpp station_driver.cpp
  PUBLIC_DEPS tp_transport tp_supervisor tp_lang tp_session tp_link_profile
  PRIVATE_DEPS tp_operator tp_master tp_scenario tp_log nlohmann_json::nlohmann_json)
tp_executable(operator_station SOURCES main.cpp
  DEPS tp_station_app tp_session tp_cmdgen tp_dds tp_runtime tp_scenario tp_time tp_log tp_lang tp_ui CLI11::CLI11)
