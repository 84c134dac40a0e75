#pragma once
// The in-process rig: a station (a written program or a live session with its operator), the
// in-memory link with the emulator's model and seed, and the workcell runner, in one process on a
// simulated clock stepped at the workcell's physics rate (1 ms), as fast as the CPU allows, or
// jumped over idle time (RigOptions::jump_idle, idle_jump.h). Used by
// `teleprog run --mode in-process`, the experiments and the tests; the same inputs and seed give
// the same report, wall time aside.
//
//   run::InProcessRig rig(scenario, profile, *station, {.seed = 1});
//   rig.run(900.0);
//   station::RunReport r = rig.report();   // summary, bytes, virtual-world figures, object errors

#include "common/link_profile/link_profile.h"
#include "common/scenario/scenario.h"
#include "operator_station/app/report.h"
#include "operator_station/app/station_driver.h"

#include <cstdint>
#include <functional>
#include <string>
#include <memory>
#include <vector>

namespace teleprog::workcell {
class WorkcellRunner;
}

namespace teleprog::run {

struct RigOptions {
  std::uint64_t seed = 1;  ///< the link's draws
  /// The workcell's link-loss watchdog [s] (workcell::RunnerOptions::watchdog_s; 0: off).
  double watchdog_s = 0.0;
  /// The workcell's execution log (workcell::RunnerOptions::execution_log; "": none).
  std::string execution_log;
  /// The workcell keeps a result row per command (workcell::RunnerOptions::keep_results).
  bool keep_results = true;
  /// Called with every stream the station submits (for --commands-out).
  std::function<void(const station::SentStream&)> on_stream;
  /// Paced: the simulated clock advances no faster than the wall clock, so that a person can
  /// operate the station (teleprog run --ui). Off: as fast as the CPU allows.
  bool paced = false;
  /// The station receives the link's LinkStatistics this often [s], as from the link emulator
  /// (0: never; they are not counted as downlink bytes).
  double link_stats_period_s = 0.0;
  /// Jump the clock over idle time instead of stepping the physics through it (idle_jump.h):
  /// the same events at the same ticks, the resting physics left as it is.
  bool jump_idle = false;
};

class InProcessRig {
 public:
  /// @throws std::invalid_argument from the link model or the workcell (bad scenario, q0).
  InProcessRig(const scenario::Scenario& scenario, const link::LinkProfile& profile, station::Station& station,
               RigOptions options = {});
  ~InProcessRig();
  InProcessRig(const InProcessRig&) = delete;
  InProcessRig& operator=(const InProcessRig&) = delete;

  /// Runs until the station is done or the mission time reaches max_time_s; true when done.
  bool run(double max_time_s);
  /// The report's measured fields: the station's (summary, virtual-world figures), bytes, the
  /// final pose and object errors against the workcell's truth, wall time. The caller fills in
  /// what names the run (scenario, program, link, policy, mode, seed).
  station::RunReport report() const;

  double now_s() const;
  /// Physics steps jumped over so far (RigOptions::jump_idle).
  std::int64_t jumped_steps() const { return jumped_steps_; }
  const workcell::WorkcellRunner& workcell() const { return *workcell_; }
  /// The workcell process restarts now: a new runner on the same execution log (needs one) takes
  /// over the link; what the old one had not yet handed the link is lost with it.
  /// @throws std::logic_error without an execution log.
  void restart_workcell();
  /// The station process restarts now: `station` (a new one, alive as long as the rig runs)
  /// takes over the link once a workcell state reaches it; the old one is no longer called, and
  /// what it had handed the link stays in flight.
  void replace_station(station::Station& station);
  /// Every remote error the station took, in order.
  const std::vector<supervisor::RemoteError>& errors() const { return errors_; }

 private:
  /// One physics step of the workcell with the link and the station around it; true when the
  /// station is done (checked once the messages due now reached it, before the workcell steps).
  bool tick();
  /// Paced runs: sleeps while the simulated clock is ahead of the wall clock since the start.
  void pace(double wall_start_s, double sim_start_s) const;
  /// LinkStatistics of both directions to the station when due (link_stats_period_s).
  void deliver_link_statistics(double now_s);
  /// With jump_idle: skips the ticks before the next event while the workcell is at rest.
  void jump_idle(double max_time_s);
  struct Parts;
  const scenario::Scenario& scenario_;
  station::Station* station_;
  RigOptions options_;
  std::unique_ptr<Parts> parts_;
  std::unique_ptr<workcell::WorkcellRunner> workcell_;
  std::vector<supervisor::RemoteError> errors_;
  std::uint64_t downlink_bytes_ = 0;
  bool link_up_ = false;
  double restart_offset_s_ = 0;  // mission time at the workcell's last restart (its clock starts at 0)
  double wall_s_ = 0;
  double next_link_stats_s_ = 0;
  std::uint64_t link_stats_seq_ = 1;
  std::int64_t jumped_steps_ = 0;
};

}  // namespace teleprog::run
