tp_library(tp_geometry SOURCES rpy.cpp displacement.cpp pose.cpp mesh_file.cpp mesh_check.cpp convex_decomposition.cpp PUBLIC_DEPS Eigen3::Eigen)
