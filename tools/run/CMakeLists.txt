# teleprog run: a scenario's teleprogram end to end, in one process on a simulated clock (rig.h:
# the in-memory link) or as the three real processes over DDS.
tp_library(tp_run SOURCES idle_jump.cpp rig.cpp run.cpp soak.cpp
  PUBLIC_DEPS tp_station_app tp_link_profile tp_scenario tp_ui
  PRIVATE_DEPS tp_workcell_app tp_cmdgen tp_link tp_dds tp_lang tp_runtime tp_time tp_log)
