# Scenario file description structs and loader (robot file, scene model, remote truth, workcell).
tp_library(tp_scenario SOURCES scenario.cpp PUBLIC_DEPS tp_config tp_geometry tp_robot)
