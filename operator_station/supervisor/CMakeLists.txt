tp_library(tp_supervisor SOURCES supervisor.cpp PUBLIC_DEPS tp_lang tp_transport)
