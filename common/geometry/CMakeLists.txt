tp_library(tp_geometry SOURCES rpy.cpp displacement.cpp pose.cpp PUBLIC_DEPS Eigen3::Eigen)
