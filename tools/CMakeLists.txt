add_subdirectory(teleprog)
add_subdirectory(link_bench)
