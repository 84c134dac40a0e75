# The browser tests (web/test/*.test.mjs): Debian's Chromium, headless through playwright-core,
# against a real station (teleprog run --ui, in-process, paced at wall-clock time) inside the
# loopback namespace, each on its own port. Screenshots and the measured key-to-screen latency go
# to <build>/test-artifacts/browser. Paced and CPU-hungry (software WebGL): never in parallel.
if(NOT TELEPROG_HAVE_WEB)
  return()
endif()
find_program(TP_NODE_EXE node REQUIRED)
set(TP_NETNS ${PROJECT_SOURCE_DIR}/scripts/netns-run)
set(TP_BROWSER_OUT ${PROJECT_BINARY_DIR}/test-artifacts/browser)
foreach(t IN ITEMS "drive;browser_a_person_drives_table_slide_by_keyboard;18717"
                   "error;browser_a_remote_error_alerts_and_resume_finishes_the_task;18718")
  list(GET t 0 file)
  list(GET t 1 name)
  list(GET t 2 port)
  add_test(NAME ${name}
    COMMAND ${TP_NETNS} ${TP_NODE_EXE} ${PROJECT_SOURCE_DIR}/web/test/${file}.test.mjs
            --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR} --port ${port} --out ${TP_BROWSER_OUT})
  set_tests_properties(${name} PROPERTIES LABELS browser RUN_SERIAL TRUE TIMEOUT 400)
endforeach()
