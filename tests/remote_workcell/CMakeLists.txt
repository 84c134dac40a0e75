foreach(dir control sim interpreter app)
  add_subdirectory(${dir})
endforeach()
