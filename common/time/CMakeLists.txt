tp_library(tp_time SOURCES clock.cpp)
