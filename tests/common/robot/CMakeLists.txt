tp_gtest(tp_robot_tests
  SOURCES robot_model_test.cpp kinematics_test.cpp limits_test.cpp geometry_test.cpp
          slave_test.cpp
  DEPS tp_robot tp_config tp_geometry
  LABELS unit)
tp_benchmark(tp_robot_bench SOURCES kinematics_bench.cpp DEPS tp_robot)
