#pragma once
// The soak (issue 19): thousands of commands in one process over a faulty link (loss,
// duplication, reordering, outages), checked on the workcell's own execution log: none lost,
// none executed twice; with the station's figures and the process's resident memory as it goes.
//
//   run::SoakOptions o;
//   o.commands = 10000;
//   o.link = "configs/links/lossy_outage.yaml";
//   const run::SoakResult r = run::run_soak(o);   // r.ok(): every command executed exactly once
//
// The teleprogram is generated: streams of four commands (a tolerance, a vector label, free
// space, a 4 mm move alternating along y) over scenarios/table_touch.yaml's workcell, sent by a
// written-program station (station_driver.h) at an operator pace of 1 cm/s.

#include <cstdint>
#include <string>
#include <vector>

namespace teleprog::run {

struct SoakOptions {
  std::size_t commands = 10000;   ///< rounded up to whole streams of four
  std::string link = "configs/links/lossy_outage.yaml";
  std::string scenario = "scenarios/table_touch.yaml";
  std::uint64_t seed = 1;
  std::string execution_log;      ///< where the workcell logs ("": a file in /tmp, removed after)
  double max_time_s = 1.0e5;      ///< mission-time limit
  double sample_every_s = 100;    ///< a progress sample (memory, commands done) this often
};

struct SoakSample {
  double t_s = 0;
  std::size_t commands_done = 0;  ///< at the station
  std::size_t rss_kb = 0;         ///< VmRSS of this process
};

struct SoakResult {
  std::size_t commands = 0;            ///< in the program
  std::size_t executed_once = 0;       ///< by the workcell's log
  std::size_t executed_twice = 0;      ///< more than once (must be 0)
  std::size_t lost = 0;                ///< never done at the workcell (must be 0)
  bool station_done = false;           ///< the station confirmed every command
  double mission_time_s = 0;
  std::uint64_t retransmissions = 0, uplink_bytes = 0, stream_bytes = 0, statuses_inferred = 0;
  std::vector<SoakSample> samples;
  double wall_time_s = 0;
  bool ok() const { return station_done && lost == 0 && executed_twice == 0 && executed_once == commands; }
};

/// @throws what run_scenario's loaders throw (bad scenario or profile).
SoakResult run_soak(const SoakOptions& options);

/// The soak's teleprogram text: `commands` rounded up to streams of four.
std::string soak_program(std::size_t commands);

}  // namespace teleprog::run
