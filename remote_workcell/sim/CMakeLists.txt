# The workcell physics: Bullet (double precision) PUMA 560 multibody, compliant wrist, gripper, true
# objects. Bullet stays private (pimpl).
if(NOT TARGET tp_scenario)
  # common/CMakeLists.txt does not list common/scenario yet; add it from here until it does.
  add_subdirectory(${PROJECT_SOURCE_DIR}/common/scenario ${PROJECT_BINARY_DIR}/common/scenario)
endif()
tp_library(tp_sim
  SOURCES workcell_sim.cpp
  PUBLIC_DEPS tp_robot tp_scenario tp_control tp_geometry
  PRIVATE_DEPS PkgConfig::BULLET)
