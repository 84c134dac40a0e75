tp_gtest(tp_world_tests
  SOURCES polyhedron_test.cpp mesh_file_test.cpp scene_test.cpp distance_test.cpp contact_test.cpp world_test.cpp
          motion_test.cpp
  DEPS tp_world tp_geometry tp_config
  LABELS unit)
tp_benchmark(tp_world_bench SOURCES world_bench.cpp DEPS tp_world tp_geometry)
