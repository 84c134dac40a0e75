# tp_operator: the scripted operator (seed §4.3): the scenario's `plan:` (docs/plan_schema.md), the
# step object that turns it into handle readings with seeded tremor, and the client that drives the
# station session with it.
tp_library(tp_operator
  SOURCES plan.cpp tremor.cpp scripted_operator.cpp scripted_client.cpp human_client.cpp
  PUBLIC_DEPS tp_session tp_master tp_filter tp_world tp_config tp_geometry)
