#pragma once
// `teleprog run`: runs a scenario's teleprogram end to end and returns its report.
//  - in-process: the station, the in-memory link (the same link model and seed as the emulator)
//    and the workcell runner in one process on a simulated clock (rig.h); same inputs and seed
//    give the same report (wall time aside).
//  - distributed: starts link_emulator, remote_workcell and operator_station (the real
//    executables, next to this one) on their own DDS domains and stops them; the station
//    writes the report.

#include "common/link_profile/link_profile.h"
#include "operator_station/app/report.h"

#include <string>

namespace teleprog::scenario {
struct Scenario;
}

namespace teleprog::run {

struct RunOptions {
  std::string scenario;     ///< scenario YAML
  std::string program;      ///< a teleprogram (default: the scenario's `program:`; none and a
                            ///< `plan:` in the scenario: a live session)
  std::string link;         ///< link profile YAML
  std::string policy = "teleprogramming";
  std::string mode = "in-process";
  std::uint64_t seed = 1;
  std::string commands_out;
  double max_time_s = 900;  ///< mission-time limit
  int domain_a = 60;        ///< distributed mode
  std::string bin_dir;      ///< where the executables are (distributed); default: next to this one
  /// The workcell's link-loss watchdog [s] (0: off); the station then pings every quarter of it.
  double watchdog_s = 0;
  std::string execution_log;  ///< the workcell's execution log ("": none)
};

/// @throws config::Error, std::invalid_argument or std::runtime_error naming the file or value at
/// fault (a scenario with neither a plan nor a program, and no --program, among them).
station::RunReport run_scenario(const RunOptions& options);

}  // namespace teleprog::run
