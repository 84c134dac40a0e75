# tp_world: the operator station's virtual world (seed §5): B-rep polyhedra, the scene built from
# the common scenario loader (common/scenario), certified FCL distance, contact coefficient t,
# contact types, constraints, transitions. The World facade over its model (model.h) and data
# (data.h); the step's units under detail/.
tp_library(tp_world
  SOURCES polyhedron.cpp gjk.cpp distance.cpp contact.cpp scene.cpp motion.cpp
          model.cpp data.cpp world.cpp
          detail/pairs.cpp detail/broad_phase.cpp detail/time_of_contact.cpp detail/evaluation.cpp
          detail/separate.cpp detail/step.cpp
  PUBLIC_DEPS tp_scenario tp_geometry tp_config tp_log
  PRIVATE_DEPS fcl)
