tp_library(tp_config SOURCES config.cpp PUBLIC_DEPS yaml-cpp Eigen3::Eigen)
