# Unit tests mirror the source folders; integration tests run the real executables.
add_subdirectory(common)
foreach(dir robot lang link dds world slave station session operator app trajectory cmdgen supervisor interpreter workcell_app run workcell integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
