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
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(executables_reject_bad_input_with_file_line_and_field PROPERTIES
  LABELS integration TIMEOUT 120)
add_test(NAME distributed_and_in_process_runs_agree_on_task_time
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_modes_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR})
set_tests_properties(distributed_and_in_process_runs_agree_on_task_time PROPERTIES
  LABELS integration RUN_SERIAL TRUE TIMEOUT 400)
# A short distributed soak (issue 19): the three processes over a faulty link, checked on the workcell's log.
add_test(NAME distributed_soak_executes_every_command_exactly_once
  COMMAND ${TP_NETNS} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/soak_distributed_test.py
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR} --domain 144)
set_tests_properties(distributed_soak_executes_every_command_exactly_once PROPERTIES
  LABELS integration TIMEOUT 420)
