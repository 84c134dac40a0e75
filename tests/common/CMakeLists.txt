tp_gtest(tp_common_tests
  SOURCES geometry/rpy_test.cpp geometry/displacement_test.cpp geometry/convex_decomposition_test.cpp
          geometry/mesh_check_test.cpp
          time/clock_test.cpp
          config/config_test.cpp transport/reliable_test.cpp transport/messages_test.cpp
          transport/command_codec_test.cpp transport/link_frame_test.cpp transport/compact_frame_test.cpp
          transport/downlink_queue_test.cpp transport/rtt_estimator_test.cpp
  DEPS tp_geometry tp_time tp_config tp_transport tp_log
  LABELS unit)
add_subdirectory(robot)
add_subdirectory(lang)
add_subdirectory(scenario)
add_subdirectory(link_profile)
