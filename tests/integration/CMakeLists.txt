# Integration tests: the real executables, inside a loopback-only network namespace.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(TP_NETNS ${PROJECT_SOURCE_DIR}/scripts/netns-run)
add_test(NAME three_processes_exchange_messages_with_the_configured_delay
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/three_process_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR} --domains 20 21)
# Timing-sensitive (+-5 ms): never share the two cores with other tests.
set_tests_properties(three_processes_exchange_messages_with_the_configured_delay PROPERTIES
  LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
add_test(NAME executables_reject_bad_input_with_file_line_and_field
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR})
set_tests_properties(executables_reject_bad_input_with_file_line_and_field PROPERTIES
  LABELS integration TIMEOUT 120)
add_test(NAME distributed_and_in_process_runs_agree_on_task_time
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_modes_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR})
set_tests_properties(distributed_and_in_process_runs_agree_on_task_time PROPERTIES
  LABELS integration RUN_SERIAL TRUE TIMEOUT 400)

# DDS Security (issue 19 item 5): participants without credentials or with another CA's neither
# read a command nor get one executed, and no command text is readable on the wire.
tp_executable(dds_probe SOURCES dds_probe.cpp DEPS tp_dds tp_lang tp_runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
# Its capture reads every packet on loopback: a namespace of its own (scripts/test runs the others
# in a shared one), so that no other test's plaintext traffic is in it.
add_test(NAME dds_security_keeps_intruders_out_and_commands_unreadable_on_the_wire
  COMMAND env TELEPROG_IN_NETNS=0 ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR} --domains 24 25)
set_tests_properties(dds_security_keeps_intruders_out_and_commands_unreadable_on_the_wire PROPERTIES
  LABELS integration TIMEOUT 300)

# Across hosts (issue 19 item 8): station, emulator and workcell in three network namespaces
# joined by veth pairs, configs/dds/multihost.xml edited as the README says.
add_test(NAME three_hosts_run_the_default_scenario_through_the_emulator_gateway
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR} --domains 84 85)
set_tests_properties(three_hosts_run_the_default_scenario_through_the_emulator_gateway PROPERTIES
  LABELS integration TIMEOUT 300)

# A short distributed soak (issue 19): the three processes over a faulty link, checked on the workcell's log.
add_test(NAME distributed_soak_executes_every_command_exactly_once
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/soak_distributed_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR} --domain 144)
set_tests_properties(distributed_soak_executes_every_command_exactly_once PROPERTIES
  LABELS integration TIMEOUT 420)

# A station restarted mid-task joins the mission (issue 19 item 4): the first station is killed, a
# second one takes the workcell's state and finishes; nothing runs twice by the workcell's log.
add_test(NAME a_restarted_station_joins_the_mission_and_nothing_runs_twice
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/station_restart_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR} --domains 160 161)
set_tests_properties(a_restarted_station_joins_the_mission_and_nothing_runs_twice PROPERTIES
  LABELS integration TIMEOUT 300)
