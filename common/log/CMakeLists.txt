tp_library(tp_log SOURCES log.cpp PUBLIC_DEPS spdlog::spdlog)
