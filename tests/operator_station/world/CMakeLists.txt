tp_gtest(tp_world_tests
  SOURCES polyhedron_test.cpp mesh_file_test.cpp scene_test.cpp distance_test.cpp contact_test.cpp world_test.cpp
          motion_test.cpp world_configuration_test.cpp
          detail/pairs_test.cpp detail/broad_phase_test.cpp detail/time_of_contact_test.cpp
          detail/bisection_test.cpp
  DEPS tp_world tp_geometry tp_config
  LABELS unit)
tp_benchmark(tp_world_bench SOURCES world_bench.cpp DEPS tp_world tp_geometry)
# Every shipped scenario's model passes `teleprog world check` (no penetration, no unwanted
# initial contact, the robot clear of the scene).
if(TARGET teleprog)
  file(GLOB TP_SHIPPED_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml
       ${PROJECT_SOURCE_DIR}/scenarios/examples/*.yaml)
  foreach(scenario ${TP_SHIPPED_SCENARIOS})
    file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR} ${scenario})
    add_test(NAME "world_check_passes_on_${name}" COMMAND $<TARGET_FILE:teleprog> world check ${scenario})
    set_tests_properties("world_check_passes_on_${name}" PROPERTIES LABELS unit TIMEOUT 60)
  endforeach()
endif()
