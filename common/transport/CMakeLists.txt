tp_library(tp_transport SOURCES messages.cpp command_codec.cpp link_frame.cpp reliable.cpp arrival_log.cpp)
