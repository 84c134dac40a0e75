add_subdirectory(teleprog)
