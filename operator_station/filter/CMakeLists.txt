# tp_filter: kinesthetic feedback by motion filtering (seed §6): the free, freeze, slide, pivot and
# push modes as step functions over the world's constraints, and the mode state machine.
tp_library(tp_filter
  SOURCES modes.cpp filter.cpp mode_controller.cpp
  PUBLIC_DEPS tp_world tp_geometry)
