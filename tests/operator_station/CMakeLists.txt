foreach(dir world slave filter master trajectory cmdgen supervisor session operator app ui)
  add_subdirectory(${dir})
endforeach()
