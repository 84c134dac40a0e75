#pragma once
// `teleprog run`: runs a scenario's teleprogram end to end and returns its report.
//  - in-process: the station, the in-memory link (the same link model and seed as the emulator)
//    and the workcell runner in one process on a simulated clock (rig.h); same inputs and seed
//    give the same report (wall time aside).
//  - distributed: starts link_emulator, remote_workcell and operator_station (the real
//    executables, next to this one) on their own DDS domains and stops them; the station
//    writes the report.

#include "common/lang/ast.h"
#include "common/link_profile/link_profile.h"
#include "common/scenario/scenario.h"
#include "operator_station/app/report.h"
#include "operator_station/ui/ui_run.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::run {

struct RunOptions {
  std::string scenario;     ///< scenario YAML
  std::string program;      ///< a teleprogram (default: the scenario's `program:`; none and a
                            ///< `plan:` in the scenario: a live session)
  std::string link;         ///< link profile YAML
  /// Replaces the profile's one-way delay, both ways (the delay sweeps: "earth_moon @ tau 5 s").
  std::optional<double> delay_s;
  std::string policy = "teleprogramming";
  std::string mode = "in-process";
  std::uint64_t seed = 1;
  std::string commands_out;
  double max_time_s = 900;  ///< mission-time limit
  /// Remote errors a live session recovers before it gives up (default: the session's).
  std::optional<int> max_recoveries;
  /// In-process: jump the clock over idle time (RigOptions::jump_idle).
  bool jump_idle = false;
  /// In-process: replaces the scenario's injected errors (workcell.faults).
  std::optional<scenario::FaultParams> faults;
  int domain_a = 60;        ///< distributed mode
  std::string bin_dir;      ///< where the executables are (distributed); default: next to this one
  std::string security_dir; ///< distributed: DDS Security credentials for all three ("" : none)
  /// --ui: the browser display on the live session (a person operates it, or watches the
  /// scenario's plan); in-process runs are then paced at wall-clock time.
  ui::UiOptions ui;
  /// Called with the display's URL once its server listens (in-process).
  std::function<void(const std::string& url)> on_ui_ready;
  /// The workcell's link-loss watchdog [s] (0: off); the station then pings every quarter of it.
  double watchdog_s = 0;
  std::string execution_log;  ///< the workcell's execution log ("": none)
};

/// What a run of a scenario reads, before anything starts.
struct RunInputs {
  std::string scenario_path;                ///< resolved (runtime::find_project_file)
  scenario::Scenario scenario;
  std::optional<std::string> program_path;  ///< --program, else the scenario's program:; none: a live plan
  std::optional<lang::Program> program;
};

/// Loads the scenario and the teleprogram the run sends (`program`, else the scenario's
/// `program:`), then builds the station the run would build and drops it, so a plan that does
/// not fit the scene or a teleprogram that does not parse is reported here, not by a process
/// started later. `teleprog world check` checks a scenario with it too.
/// @throws config::Error, std::invalid_argument or std::runtime_error naming the file, line and
/// field at fault (a scenario with neither a plan nor a program, and no program given, among them).
RunInputs load_run_inputs(const std::string& scenario, const std::string& program = "");

/// What `teleprog world check` rejects: a scenario that can run (it has a `plan:` or a
/// `program:`) is loaded as load_run_inputs does; one with a `robot:` but nothing to run is
/// loaded as a whole scenario; a scene-only file (no robot, plan or program: the examples for
/// world check) is left to the scene loader. Returns the loaded scenario when there is one.
/// @throws as load_run_inputs.
std::optional<scenario::Scenario> check_scenario_file(const std::string& scenario);

/// The elementary motions (supervisor::is_elementary_motion: the seed's §2.2 "elementary task
/// commands") of a run, from the station's tracked commands.
struct MotionCounts {
  std::uint64_t done = 0;     ///< confirmed done
  std::uint64_t failed = 0;   ///< failed at the remote (each one an error)
  /// Mean start-to-end time of the executed ones (done or failed) whose start came back [s]: the
  /// seed's t, "the time an elementary command takes to execute" (an injected guard-not-met
  /// failure runs its motion to the end).
  double mean_s = 0;
};
MotionCounts count_motions(const std::vector<supervisor::TrackedCommand>& commands,
                           const supervisor::FoldedHistory& folded = {});

/// A run's report and what the experiments measure beyond it (in-process only).
struct RunOutcome {
  station::RunReport report;
  MotionCounts motions;
  std::uint64_t faults_injected = 0;  ///< errors the workcell's fault injector made
  std::int64_t jumped_steps = 0;      ///< physics steps jumped over (RunOptions::jump_idle)
};

/// @throws as load_run_inputs, or for a bad link profile, delay, policy or mode.
station::RunReport run_scenario(const RunOptions& options);
/// The same, with the outcome's figures (distributed runs fill in only the report).
RunOutcome run_scenario_outcome(const RunOptions& options);

}  // namespace teleprog::run
