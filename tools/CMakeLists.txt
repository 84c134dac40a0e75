add_subdirectory(run)
add_subdirectory(sweep)
add_subdirectory(teleprog)
add_subdirectory(link_bench)
