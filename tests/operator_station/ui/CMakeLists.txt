# The browser display's station side: the protocol and access rules, the server on loopback
# sockets, and the human path end to end through the protocol without a browser.
tp_gtest(tp_ui_tests SOURCES protocol_test.cpp server_test.cpp human_path_test.cpp
  DEPS tp_ui tp_run tp_session tp_scenario tp_link_profile tp_dds tp_robot tp_world nlohmann_json::nlohmann_json
  LABELS unit)
# The station loop's cycle with and without a browser client, side by side (scripts/bench).
tp_benchmark(tp_ui_bench SOURCES ui_bench.cpp DEPS tp_ui tp_run tp_scenario tp_link_profile tp_dds tp_time)
