tp_library(tp_workcell_app SOURCES error_report.cpp execution_log.cpp link_responder.cpp link_settings.cpp
  workcell_runner.cpp workcell_runner_idle.cpp
  PUBLIC_DEPS tp_transport tp_link_profile tp_interpreter tp_control tp_faults tp_scenario tp_robot
  PRIVATE_DEPS tp_sim tp_lang tp_log)
tp_executable(remote_workcell SOURCES main.cpp
  DEPS tp_workcell_app tp_dds tp_runtime tp_time tp_log tp_lang nlohmann_json::nlohmann_json CLI11::CLI11)
