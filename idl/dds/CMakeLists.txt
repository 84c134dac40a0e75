# dds: IDL <-> domain structs and the Fast DDS transport adapter (docs/architecture.md: depends on
# common and idl only). The command mapping follows the language's signatures (tp_lang).
tp_library(tp_dds SOURCES convert.cpp convert_command.cpp dds_endpoint.cpp security.cpp site.cpp
  PUBLIC_DEPS tp_transport tp_runtime
  PRIVATE_DEPS tp_idl tp_lang tp_log)
# convert.h exposes generated types to the dds tests only.
target_link_libraries(tp_dds PUBLIC tp_idl)
