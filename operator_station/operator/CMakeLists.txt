# tp_operator: the scripted operator (seed §4.3): the scenario's `plan:` (docs/plan_schema.md) and
# the step object that turns it into handle readings for the station loop, with seeded tremor.
tp_library(tp_operator
  SOURCES plan.cpp tremor.cpp scripted_operator.cpp
  PUBLIC_DEPS tp_master tp_filter tp_world tp_config tp_geometry)
