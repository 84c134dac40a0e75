# tp_link: the link model as a pure library (profiles, channels, stats, in-memory transport).
tp_library(tp_link
  SOURCES profile.cpp channel.cpp stats.cpp in_memory_link.cpp
  PUBLIC_DEPS tp_config tp_transport tp_time)
