# One launcher binary with subcommands; each area adds a <area>_cmd.cpp that registers itself.
file(GLOB TP_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cmd.cpp)
set(TP_CLI_DEPS tp_log tp_config tp_geometry nlohmann_json::nlohmann_json CLI11::CLI11)
foreach(lib tp_robot tp_lang tp_link tp_world tp_slave tp_run tp_sweep tp_runtime)
  if(TARGET ${lib})
    list(APPEND TP_CLI_DEPS ${lib})
  endif()
endforeach()
tp_executable(teleprog SOURCES main.cpp ${TP_CLI_COMMANDS} DEPS ${TP_CLI_DEPS})
