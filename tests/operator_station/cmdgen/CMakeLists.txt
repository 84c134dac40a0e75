tp_gtest(tp_cmdgen_tests
  SOURCES task_frame_test.cpp command_generator_test.cpp command_writer_test.cpp base_frame_test.cpp
  DEPS tp_cmdgen LABELS unit)
# Uplink bytes of the scripted slide-and-pivot task versus 30 Hz 6-DOF setpoints (prints a report).
tp_executable(cmdgen_uplink_bench SOURCES uplink_bench.cpp DEPS tp_cmdgen)
