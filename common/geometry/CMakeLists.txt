tp_library(tp_geometry SOURCES rpy.cpp displacement.cpp pose.cpp mesh_file.cpp PUBLIC_DEPS Eigen3::Eigen)
