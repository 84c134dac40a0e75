#include "tools/run/run.h"

#include "common/lang/program_file.h"
#include "common/runtime/runtime.h"
#include "common/scenario/scenario.h"
#include "idl/dds/dds_endpoint.h"
#include "operator_station/cmdgen/command_writer.h"
#include "operator_station/supervisor/supervisor.h"
#include "tools/run/rig.h"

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

/// The station's heartbeat for a workcell watchdog: four pings within its silence.
double heartbeat_for(double watchdog_s) { return watchdog_s / 4; }

station::RunReport in_process(const RunOptions& o, const scenario::Scenario& scenario,
                              const std::optional<lang::Program>& program, const link::LinkProfile& profile) {
  station::StationOptions station_options = station::options_for(o.policy, profile, &dds::link_frame_size);
  station_options.supervisor.heartbeat_s = heartbeat_for(o.watchdog_s);
  auto station = station::make_station(scenario, program, station_options);
  std::ofstream commands;
  RigOptions rig_options;
  rig_options.seed = o.seed;
  rig_options.watchdog_s = o.watchdog_s;
  rig_options.execution_log = o.execution_log;
  if (!o.commands_out.empty()) {
    commands.open(o.commands_out);
    if (!commands) throw std::runtime_error("cannot write '" + o.commands_out + "'");
    rig_options.on_stream = [&](const station::SentStream& s) {
      cmdgen::write_commands(commands, s.id, s.first_seq, s.commands);
    };
  }
  InProcessRig rig(scenario, profile, *station, rig_options);
  rig.run(o.max_time_s);
  return rig.report();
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
  if (o.watchdog_s > 0) args.insert(args.end(), {"--heartbeat", std::to_string(heartbeat_for(o.watchdog_s))});
  return args;
}

station::RunReport distributed(const RunOptions& o, const std::string& program_path, const std::string& link_path) {
  const std::string bin = o.bin_dir.empty() ? runtime::executable_dir() : o.bin_dir;
  const std::string a = std::to_string(o.domain_a), b = std::to_string(o.domain_a + 1);
  const std::string report_path = "/tmp/teleprog_run_" + std::to_string(getpid()) + ".json";
  const pid_t emulator = spawn({bin + "/link_emulator", "--profile", link_path, "--domain-a", a, "--domain-b", b,
                                "--seed", std::to_string(o.seed), "--log-level", "warn", "--rt-priority", "20"});
  std::vector<std::string> remote_args = {bin + "/remote_workcell", "--scenario", o.scenario, "--domain", b,
                                          "--link", link_path, "--log-level", "warn", "--rt-priority", "20"};
  if (o.watchdog_s > 0) remote_args.insert(remote_args.end(), {"--watchdog", std::to_string(o.watchdog_s)});
  if (!o.execution_log.empty()) remote_args.insert(remote_args.end(), {"--exec-log", o.execution_log});
  const pid_t remote = spawn(remote_args);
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

station::RunReport run_scenario(const RunOptions& o) {
  if (o.mode != "in-process" && o.mode != "distributed") {
    throw std::invalid_argument("unknown mode '" + o.mode + "' (expected distributed or in-process)");
  }
  supervisor::policy_from_name(o.policy);  // validates the name
  const std::string scenario_path = runtime::find_project_file(o.scenario);
  const std::string link_path = runtime::find_project_file(o.link);
  const auto scenario = scenario::load_scenario(scenario_path);
  const auto profile = link::load_profile(link_path);
  RunOptions resolved = o;
  resolved.scenario = scenario_path;
  const std::optional<std::string> program_path = program_path_of(o, scenario);
  std::optional<lang::Program> program;
  if (program_path) program = lang::load_program_file(*program_path);
  station::RunReport report = o.mode == "in-process" ? in_process(resolved, scenario, program, profile)
                                                     : distributed(resolved, program_path.value_or(""), link_path);
  report.scenario = o.scenario;
  report.program = program_path ? *program_path : "(live: plan of " + scenario_path + ")";
  report.link_profile = profile.name;
  report.policy = o.policy;
  report.mode = o.mode;
  report.seed = o.seed;
  report.one_way_delay_s = profile.uplink.delay_s;
  return report;
}

}  // namespace teleprog::run
