# dds: IDL <-> domain structs and the Fast DDS transport adapter (ARCHITECTURE.md §2: depends on
# common and idl only).
tp_library(tp_dds SOURCES convert.cpp dds_endpoint.cpp site.cpp
  PUBLIC_DEPS tp_transport tp_runtime
  PRIVATE_DEPS tp_idl tp_log)
# convert.h exposes generated types to the link emulator and the dds tests only.
target_link_libraries(tp_dds PUBLIC tp_idl)
