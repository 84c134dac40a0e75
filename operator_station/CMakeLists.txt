# Algorithm libraries depend on common only; app wires in dds (docs/architecture.md §3).
foreach(dir world slave contact filter master trajectory cmdgen supervisor session operator app ui)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
