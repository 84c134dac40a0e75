#include "tools/run/run.h"

#include "common/lang/program_file.h"
#include "common/runtime/runtime.h"
#include "common/scenario/scenario.h"
#include "idl/dds/dds_endpoint.h"
#include "operator_station/cmdgen/command_writer.h"
#include "operator_station/supervisor/supervisor.h"
#include "remote_workcell/app/workcell_runner.h"
#include "tools/run/rig.h"

#include <fmt/format.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <signal.h>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>

extern char** environ;

namespace teleprog::run {
namespace {

RunOutcome in_process(const RunOptions& o, const scenario::Scenario& scenario,
                      const std::optional<lang::Program>& program, const link::LinkProfile& profile) {
  station::StationOptions options = station::options_for(o.policy, profile, &dds::link_frame_size);
  if (o.max_recoveries) options.max_recoveries = *o.max_recoveries;
  auto station = station::make_station(scenario, program, options);
  std::ofstream commands;
  RigOptions rig_options;
  rig_options.seed = o.seed;
  rig_options.jump_idle = o.jump_idle;
  if (!o.commands_out.empty()) {
    commands.open(o.commands_out);
    if (!commands) throw std::runtime_error("cannot write '" + o.commands_out + "'");
    rig_options.on_stream = [&](const station::SentStream& s) {
      cmdgen::write_commands(commands, s.id, s.first_seq, s.commands);
    };
  }
  InProcessRig rig(scenario, profile, *station, rig_options);
  rig.run(o.max_time_s);
  RunOutcome outcome;
  outcome.report = rig.report();
  outcome.motions = count_motions(station->commands());
  outcome.faults_injected = rig.workcell().faults().injected();
  outcome.jumped_steps = rig.jumped_steps();
  return outcome;
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot start " + args[0]);
  }
  return pid;
}

void stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
}

std::vector<std::string> station_command(const RunOptions& o, const std::string& bin, const std::string& a,
                                         const std::string& program_path, const std::string& link_path,
                                         const std::string& report_path) {
  std::vector<std::string> args = {bin + "/operator_station", "--domain", a};
  if (!program_path.empty()) {  // else the scenario's plan drives the live session
    args.push_back("--program");
    args.push_back(program_path);
  }
  args.insert(args.end(), {"--policy", o.policy, "--link", link_path, "--scenario", o.scenario, "--seed",
                           std::to_string(o.seed), "--report", report_path, "--log-level", "warn", "--rt-priority",
                           "20", "--duration", std::to_string(o.max_time_s)});
  if (!o.commands_out.empty()) args.insert(args.end(), {"--commands-out", o.commands_out});
  return args;
}

station::RunReport distributed(const RunOptions& o, const std::string& program_path, const std::string& link_path,
                               const link::LinkProfile& profile) {
  const std::string bin = o.bin_dir.empty() ? runtime::executable_dir() : o.bin_dir;
  const std::string a = std::to_string(o.domain_a), b = std::to_string(o.domain_a + 1);
  const std::string report_path = "/tmp/teleprog_run_" + std::to_string(getpid()) + ".json";
  const pid_t emulator = spawn({bin + "/link_emulator", "--profile", link_path, "--domain-a", a, "--domain-b", b,
                                "--seed", std::to_string(o.seed), "--log-level", "warn", "--rt-priority", "20"});
  const pid_t remote = spawn({bin + "/remote_workcell", "--scenario", o.scenario, "--domain", b, "--state-rate",
                              std::to_string(1.0 / state_period_s(profile)), "--log-level", "warn", "--rt-priority",
                              "20"});
  const pid_t station_pid = spawn(station_command(o, bin, a, program_path, link_path, report_path));
  int status = 0;
  waitpid(station_pid, &status, 0);
  stop(remote);
  stop(emulator);
  station::RunReport report;
  try {
    report = station::read_report(report_path);
  } catch (const std::runtime_error&) {
    throw std::runtime_error("the station wrote no report (exit status " + std::to_string(status) + ")");
  }
  std::remove(report_path.c_str());
  return report;
}

/// The program the run sends: --program, else the scenario's `program:`; none for a live plan.
std::optional<std::string> program_path_of(const RunOptions& o, const scenario::Scenario& s) {
  if (!o.program.empty()) return runtime::find_project_file(o.program);
  if (s.program) return *s.program;
  if (s.plan) return std::nullopt;
  throw std::invalid_argument(s.source + ": the scenario has neither a plan: (a live operator) nor a program: (a "
                                         "written teleprogram), and no --program was given");
}

}  // namespace

MotionCounts count_motions(const std::vector<supervisor::TrackedCommand>& commands) {
  MotionCounts m;
  double total_s = 0;
  std::uint64_t timed = 0;
  for (const auto& c : commands) {
    if (!supervisor::is_elementary_motion(c.command.op)) continue;
    const bool failed = c.state == supervisor::CommandState::kFailed;
    if (failed) ++m.failed;
    if (c.state == supervisor::CommandState::kDone) ++m.done;
    if ((failed || c.state == supervisor::CommandState::kDone) && c.started_s >= 0 && c.finished_s >= c.started_s) {
      total_s += c.finished_s - c.started_s;
      ++timed;
    }
  }
  m.mean_s = timed > 0 ? total_s / static_cast<double>(timed) : 0.0;
  return m;
}

station::RunReport run_scenario(const RunOptions& o) { return run_scenario_outcome(o).report; }

RunOutcome run_scenario_outcome(const RunOptions& o) {
  if (o.mode != "in-process" && o.mode != "distributed") {
    throw std::invalid_argument("unknown mode '" + o.mode + "' (expected distributed or in-process)");
  }
  supervisor::policy_from_name(o.policy);  // validates the name
  const std::string scenario_path = runtime::find_project_file(o.scenario);
  const std::string link_path = runtime::find_project_file(o.link);
  auto scenario = scenario::load_scenario(scenario_path);
  if (o.faults) {
    if (o.mode != "in-process") throw std::invalid_argument("injected errors can be set only in-process (else in the scenario's workcell.faults)");
    scenario.workcell.faults = *o.faults;
  }
  auto profile = link::load_profile(link_path);
  if (o.delay_s) {
    if (!(*o.delay_s >= 0) || !std::isfinite(*o.delay_s)) {
      throw std::invalid_argument("the one-way delay must be finite and >= 0 s, got " + std::to_string(*o.delay_s));
    }
    profile.uplink.delay_s = profile.downlink.delay_s = *o.delay_s;
    profile.name += fmt::format(" @ tau {:g} s", *o.delay_s);
  }
  RunOptions resolved = o;
  resolved.scenario = scenario_path;
  const std::optional<std::string> program_path = program_path_of(o, scenario);
  std::optional<lang::Program> program;
  if (program_path) program = lang::load_program_file(*program_path);
  RunOutcome outcome;
  if (o.mode == "in-process") {
    outcome = in_process(resolved, scenario, program, profile);
  } else {
    if (o.delay_s) throw std::invalid_argument("a replaced delay needs the in-process mode (or a profile with that delay)");
    outcome.report = distributed(resolved, program_path.value_or(""), link_path, profile);
  }
  station::RunReport& report = outcome.report;
  report.scenario = o.scenario;
  report.program = program_path ? *program_path : "(live: plan of " + scenario_path + ")";
  report.link_profile = profile.name;
  report.policy = o.policy;
  report.mode = o.mode;
  report.seed = o.seed;
  report.one_way_delay_s = profile.uplink.delay_s;
  return outcome;
}

}  // namespace teleprog::run
