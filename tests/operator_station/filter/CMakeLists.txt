# Kinesthetic feedback by motion filtering: the filter modes, the mode controller, and the filter
# with the virtual world (property tests, scripted run).
tp_gtest(tp_filter_tests
  SOURCES modes_test.cpp mode_controller_test.cpp filter_world_test.cpp
  DEPS tp_filter tp_world tp_geometry
  LABELS unit)
