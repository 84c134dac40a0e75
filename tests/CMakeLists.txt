# The tests mirror the source folders (tests/common/lang tests common/lang, ...); integration/ runs
# the real executables.
add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(link_emulator)
add_subdirectory(operator_station)
add_subdirectory(remote_workcell)
add_subdirectory(tools)
add_subdirectory(integration)
add_subdirectory(web)
