foreach(dir world slave filter master trajectory cmdgen supervisor session operator app)
  add_subdirectory(${dir})
endforeach()
