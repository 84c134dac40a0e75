#pragma once
// `teleprog run`: runs a scenario's teleprogram end to end and returns its report.
//  - in-process: station session, in-memory link (the same link model and seed as the emulator)
//    and workcell runner in one process on a simulated clock, 1 ms steps, as fast as the CPU
//    allows; same inputs and seed give the same report (wall time aside).
//  - distributed: starts link_emulator, remote_workcell and operator_station (the real
//    executables, next to this one) on their own DDS domains and stops them; the station
//    writes the report.

#include "link_emulator/link/profile.h"
#include "operator_station/app/report.h"

#include <string>

namespace teleprog::scenario {
struct Scenario;
}

namespace teleprog::run {

struct RunOptions {
  std::string scenario;     ///< scenario YAML
  std::string program;      ///< its teleprogram (default: the scenario's path with .tp; none and
                            ///< a `plan:` in the scenario: a live session)
  std::string link;         ///< link profile YAML
  std::string policy = "teleprogramming";
  std::string mode = "in-process";
  std::uint64_t seed = 1;
  std::string commands_out;
  double max_time_s = 900;  ///< mission-time limit
  int domain_a = 60;        ///< distributed mode
  std::string bin_dir;      ///< where the executables are (distributed); default: next to this one
};

/// @throws config::Error or std::runtime_error naming the file or value at fault.
station::RunReport run_scenario(const RunOptions& options);

/// The workcell's state period for a link: sparse enough to leave a slow downlink to the
/// statuses (at most a fifth of its bandwidth), never faster than 2 Hz.
double state_period_s(const link::LinkProfile& profile);

/// True when the run is a live session (operator_station/app/live_session.h): the scenario has a
/// `plan:` and no program was given. The scripted operator then works in the station's virtual
/// world and the station generates the commands (in-process mode only).
bool live_session(const RunOptions& options, const scenario::Scenario& scenario);

/// The program path used when RunOptions::program is empty: the scenario's path with .tp.
std::string default_program(const std::string& scenario);

}  // namespace teleprog::run
