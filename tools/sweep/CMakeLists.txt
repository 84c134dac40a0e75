# teleprog sweep: delay-sweep experiments over grids of scenarios, policies, links and injected
# error rates (docs/experiments.md), run in process, one process per run, into a CSV.
tp_library(tp_sweep SOURCES sweep_config.cpp generated_task.cpp results.cpp theory.cpp pool.cpp progress.cpp sweep.cpp
  PUBLIC_DEPS tp_config tp_scenario
  PRIVATE_DEPS tp_run tp_station_app tp_supervisor tp_link_profile tp_runtime tp_time nlohmann_json::nlohmann_json)
