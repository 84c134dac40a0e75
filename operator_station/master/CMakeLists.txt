# tp_master: the master side of kinesthetic feedback (seed §4.3-4.4, §10.2): handle (f, τ) -> Δd,
# input sources (scripted, UI events, SpaceMouse via libspnav loaded at run time), the master
# device model with reindexing, haptic rendering, and the Cartesian station loop.
tp_library(tp_master
  SOURCES input.cpp source.cpp device.cpp haptics.cpp station_loop.cpp loop_config.cpp operator_io.cpp
  PUBLIC_DEPS tp_filter tp_world tp_geometry tp_config
  PRIVATE_DEPS ${CMAKE_DL_LIBS})
