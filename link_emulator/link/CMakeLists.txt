# tp_link: the link model as a pure library (channels, stats, in-memory transport), on the
# profiles of common/link_profile.
tp_library(tp_link
  SOURCES channel.cpp stats.cpp gateway.cpp in_memory_link.cpp
  PUBLIC_DEPS tp_link_profile tp_config tp_transport tp_time)
