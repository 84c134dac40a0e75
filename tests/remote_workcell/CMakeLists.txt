foreach(dir control sim interpreter faults app)
  add_subdirectory(${dir})
endforeach()
