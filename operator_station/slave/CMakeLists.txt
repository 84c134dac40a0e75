# tp_slave: the operator station's kinematic virtual slave (seed §5.1, §5.2, §5.6): the World with
# the PUMA 560 arm and its gripper in it, stepped by IK + FK + the World's contact-limited motion.
tp_library(tp_slave
  SOURCES virtual_slave.cpp slave_scenario.cpp
  PUBLIC_DEPS tp_world tp_robot tp_geometry tp_config tp_scenario)
