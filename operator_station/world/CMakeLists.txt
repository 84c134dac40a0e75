# tp_world: the operator station's virtual world (seed §5): B-rep polyhedra, the scene built from
# the common scenario loader (common/scenario),
# certified FCL distance, contact coefficient t, contact types, constraints, transitions.
tp_library(tp_world
  SOURCES polyhedron.cpp gjk.cpp distance.cpp contact.cpp scene.cpp motion.cpp world.cpp
  PUBLIC_DEPS tp_scenario tp_geometry tp_config tp_log
  PRIVATE_DEPS fcl)
