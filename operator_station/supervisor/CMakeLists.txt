tp_library(tp_supervisor SOURCES supervisor.cpp run_summary.cpp PUBLIC_DEPS tp_lang tp_transport)
