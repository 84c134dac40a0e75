# common: depends on nothing of ours (ARCHITECTURE.md §2). One target per folder.
add_subdirectory(log)
add_subdirectory(geometry)
add_subdirectory(time)
add_subdirectory(config)
add_subdirectory(runtime)
add_subdirectory(transport)
add_subdirectory(robot)
add_subdirectory(lang)
