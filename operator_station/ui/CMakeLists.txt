# tp_ui: the browser display and live operator input (issue 17): the protocol (JSON), the station
# as the browser drives or watches it, and the HTTP/WebSocket server. An adapter (a port) of the
# application: no algorithm library depends on it. Boost.Beast is compiled in server.cpp only.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
tp_library(tp_ui_core SOURCES access.cpp display.cpp protocol.cpp ui_station.cpp
  PUBLIC_DEPS tp_station_app tp_session tp_operator tp_link_profile tp_robot
  PRIVATE_DEPS tp_master tp_scenario tp_lang tp_log nlohmann_json::nlohmann_json)
tp_library(tp_ui SOURCES server.cpp ui_run.cpp
  PUBLIC_DEPS tp_ui_core
  PRIVATE_DEPS tp_log tp_runtime tp_scenario Boost::headers Threads::Threads)
