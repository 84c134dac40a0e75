tp_library(tp_transport SOURCES messages.cpp reliable.cpp arrival_log.cpp)
