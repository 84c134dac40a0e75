# tp_link_profile: the link profile schema (configs/links/*.yaml, docs/link_model.md) as plain
# description structs: the emulator models the link from it, the station reads its delays.
tp_library(tp_link_profile SOURCES link_profile.cpp PUBLIC_DEPS tp_config)
