#include "tools/run/soak.h"

#include "common/lang/parser.h"
#include "common/link_profile/link_profile.h"
#include "common/runtime/runtime.h"
#include "common/scenario/scenario.h"
#include "common/time/clock.h"
#include "idl/dds/dds_endpoint.h"
#include "remote_workcell/app/execution_log.h"
#include "tools/run/rig.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace teleprog::run {
namespace {

std::size_t rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return static_cast<std::size_t>(std::stoul(line.substr(6)));
  }
  return 0;
}

std::size_t done_at_station(const station::Station& s) {
  return s.summary().stats.commands_executed;
}

}  // namespace

std::string soak_program(std::size_t commands) {
  std::ostringstream p;
  const std::size_t streams = (commands + 3) / 4;
  for (std::size_t i = 0; i < streams; ++i) {
    p << "Stream " << i + 1 << " seq " << 4 * i + 1 << " {\n"
      << "  Tolerance (0.01, 0.05; 0.03, 0.1)\n"
      << "  LabelVector (v1, <0.1, 0.0" << i % 7 << ", 0.3>)\n"
      << "  FreeSpace ()\n"
      << "  Move (<0, " << (i % 2 == 0 ? "0.004" : "-0.004") << ", 0>, 0)\n"
      << "}\n";
  }
  return p.str();
}

SoakResult run_soak(const SoakOptions& o) {
  const auto scenario = scenario::load_scenario(runtime::find_project_file(o.scenario));
  const auto profile = link::load_profile(runtime::find_project_file(o.link));
  const auto parsed = lang::parse(soak_program(o.commands));
  if (!parsed.ok()) throw std::logic_error("the soak's own program does not parse");
  station::StationOptions options = station::options_for("teleprogramming", profile, &dds::link_frame_size);
  options.operator_speed_m_per_s = 0.01;
  auto station = station::make_station(scenario, parsed.program, options);
  RigOptions rig_options;
  rig_options.seed = o.seed;
  rig_options.keep_results = false;  // the execution log is the record, as in a serving workcell
  rig_options.execution_log =
      o.execution_log.empty() ? "/tmp/teleprog_soak_" + std::to_string(getpid()) + ".log" : o.execution_log;
  std::remove(rig_options.execution_log.c_str());
  SoakResult r;
  for (const auto& s : parsed.program.streams) r.commands += s.commands.size();
  const double wall_start_s = time::SteadyClock::steady_now_s();
  {
    InProcessRig rig(scenario, profile, *station, rig_options);
    for (double until = o.sample_every_s; !r.station_done && rig.now_s() < o.max_time_s; until += o.sample_every_s) {
      r.station_done = rig.run(std::min(until, o.max_time_s));
      r.samples.push_back({rig.now_s(), done_at_station(*station), rss_kb()});
    }
    r.mission_time_s = rig.now_s();
  }
  r.wall_time_s = time::SteadyClock::steady_now_s() - wall_start_s;
  r.station_done = r.station_done && station->summary().success;
  const auto stats = station->summary().stats;
  r.retransmissions = stats.retransmissions;
  r.uplink_bytes = stats.uplink_bytes;
  r.stream_bytes = stats.stream_bytes;
  r.statuses_inferred = stats.statuses_inferred;
  // The workcell's own record: every command of the program done, each executed once.
  const workcell::ExecutionReplay log = workcell::replay_execution_log(rig_options.execution_log);
  for (std::uint64_t seq = 1; seq <= r.commands; ++seq) {
    const auto it = log.commands.find(seq);
    const auto n = log.executions.find(seq);
    const int executions = n == log.executions.end() ? 0 : n->second;
    if (it == log.commands.end() || it->second.final_event != 'D') ++r.lost;
    if (executions == 1) ++r.executed_once;
    if (executions > 1) ++r.executed_twice;
  }
  if (o.execution_log.empty()) std::remove(rig_options.execution_log.c_str());
  return r;
}

}  // namespace teleprog::run
