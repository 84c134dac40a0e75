# Unit tests mirror the source folders; integration tests run the real executables.
add_subdirectory(common)
