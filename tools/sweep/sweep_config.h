#pragma once
// A delay-sweep experiment (docs/experiments.md): the grids of runs `teleprog sweep` makes, as a
// YAML file (configs/experiments/*.yaml). Each grid is the product scenarios x policies x links
// (a profile, or the profile with its one-way delay replaced by each tau) x seeds x injected error
// rates; a sweep is one or more grids, expanded in file order into numbered grid points.
//
//   name: fig1
//   description: Figure 1 analogue: move-and-wait, total vs task time for several delays
//   max_time_s: 30000          # per run, mission time (default 3600)
//   max_recoveries: 100000     # remote errors a live session recovers (default 1000)
//   jump_idle: true            # jump idle time (default true)
//   plots: [fig1]              # what `teleprog sweep plot` draws: fig1, fig3, ratio, worked
//   marks:                     # links whose one-way delay the plots mark
//     - {label: earth-moon, link: configs/links/earth_moon.yaml}
//   grids:
//     - scenarios:             # a file, {file, program}, or a generated task
//         - scenarios/table_slide.yaml
//         - {file: scenarios/table_touch.yaml, program: scenarios/table_touch.tp}
//         - generated: {motions: [30, 60], motion_s: 1.0}
//       policies: [move-and-wait, teleprogramming]
//       links:
//         - configs/links/earth_moon.yaml
//         - {profile: configs/links/seed_tau10.yaml, tau_s: [0, 1, 2, 5, 10]}
//       seeds: [1, 2]          # the link's draws and the injected errors' (default [1])
//       faults: {n: [10, 100]}  # or {p: [...]}; kinds default [guard_not_met]; absent: the scenario's
//
// Paths are relative to the project (runtime::find_project_file). Every error is a config::Error
// "FILE:LINE:COL: field: message".

#include "common/scenario/scenario.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::sweep {

/// A generated task (generated_task.h): `motions` free-space motions of `motion_s` each.
struct TaskSpec {
  int motions = 0;
  double motion_s = 1.0;
};

struct ScenarioSpec {
  std::string label;    ///< as the config names it (part of the run key)
  std::string file;     ///< a scenario file, or "" for a generated task
  std::string program;  ///< "" or a teleprogram
  std::optional<TaskSpec> generated;
};

struct LinkSpec {
  std::string file;                          ///< the link profile
  std::vector<std::optional<double>> taus;   ///< one-way delays replacing the profile's (nullopt: its own)
};

/// One injected error rate: the per-motion probability, and the n it was given as (n = 1 / p:
/// motions per error, the failing one included, with guard_not_met faults).
struct FaultSpec {
  double p = 0;
  std::optional<double> n;
};

struct GridSpec {
  std::vector<ScenarioSpec> scenarios;
  std::vector<std::string> policies;
  std::vector<LinkSpec> links;
  std::vector<std::uint64_t> seeds{1};
  std::vector<FaultSpec> faults;  ///< empty: the scenario's own workcell.faults
  /// Default guard_not_met: every motion runs once, so n = 1 / p.
  std::vector<scenario::FaultKind> kinds{scenario::FaultKind::kGuardNotMet};
};

struct Mark {
  std::string label;
  std::string link;  ///< a link profile whose one-way delay is marked
};

struct SweepConfig {
  std::string source;  ///< the file
  std::string name, description;
  double max_time_s = 3600;
  int max_recoveries = 1000;
  bool jump_idle = true;
  std::vector<std::string> plots;
  std::vector<Mark> marks;
  std::vector<GridSpec> grids;
};

/// One run of the sweep.
struct GridPoint {
  std::size_t index = 0;  ///< in the expansion of all grids, from 0
  ScenarioSpec scenario;
  std::string policy;
  std::string link;  ///< profile file
  std::optional<double> tau_s;
  std::uint64_t seed = 1;
  std::optional<FaultSpec> fault;
  std::vector<scenario::FaultKind> kinds;
  /// Names the run independently of its index and of the output folder: what resuming and
  /// merging match on.
  std::string key() const;
};

/// @throws config::Error at the field (unknown keys, empty lists, an unknown policy, a negative
/// delay, p outside [0, 1], n < 1, p and n together, motions < 1, a file that does not exist).
SweepConfig load_sweep_config(const std::string& path);
/// The same from YAML text; `name` stands for the file in messages.
SweepConfig sweep_config_from_text(const std::string& text, const std::string& name);

/// Every grid point, grids in order, each the product in the order scenarios, policies, links
/// (taus), seeds, faults.
std::vector<GridPoint> expand(const SweepConfig& config);

}  // namespace teleprog::sweep
