tp_library(tp_interpreter SOURCES interpreter.cpp
  PUBLIC_DEPS tp_lang tp_control tp_transport tp_scenario tp_geometry)
