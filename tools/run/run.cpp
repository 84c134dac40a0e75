#include "tools/run/run.h"

#include "common/config/config.h"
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

/// The station's heartbeat for a workcell watchdog: four pings within its silence.
double heartbeat_for(double watchdog_s) { return watchdog_s / 4; }

RunOutcome in_process(const RunOptions& o, const scenario::Scenario& scenario,
                      const std::optional<lang::Program>& program, const link::LinkProfile& profile) {
  station::StationOptions options = station::options_for(o.policy, profile, &dds::link_frame_size);
  if (o.max_recoveries) options.max_recoveries = *o.max_recoveries;
  options.supervisor.heartbeat_s = heartbeat_for(o.watchdog_s);
  std::optional<ui::UiRun> display;
  std::unique_ptr<station::Station> made;
  if (o.ui.enabled) {
    display = ui::start_ui(scenario, options, profile, o.ui);
    if (o.on_ui_ready) o.on_ui_ready(display->server->url());
  } else {
    made = station::make_station(scenario, program, options);
  }
  station::Station* station = display ? display->station.get() : made.get();
  std::ofstream commands;
  RigOptions rig_options;
  rig_options.seed = o.seed;
  rig_options.jump_idle = o.jump_idle;
  rig_options.watchdog_s = o.watchdog_s;
  rig_options.execution_log = o.execution_log;
  rig_options.paced = o.ui.enabled;  // a person works at wall-clock time
  rig_options.link_stats_period_s = o.ui.enabled ? 1.0 : 0.0;  // as the link emulator's default
  if (!o.commands_out.empty()) {
    commands.open(o.commands_out);
    if (!commands) throw std::runtime_error("cannot write '" + o.commands_out + "'");
    rig_options.on_stream = [&](const station::SentStream& s) {
      cmdgen::write_commands(commands, s.id, s.first_seq, s.commands);
    };
  }
  InProcessRig rig(scenario, profile, *station, rig_options);
  rig.run(o.max_time_s);
  if (display) {  // the browsers see the end
    display->station->conclude(rig.now_s());
    display->server->flush(2.0);
  }
  RunOutcome outcome;
  outcome.report = rig.report();
  outcome.motions = count_motions(station->commands(), station->folded());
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

/// The command line with `--security DIR` when the run is secured.
std::vector<std::string> with_security(const RunOptions& o, std::vector<std::string> args) {
  if (!o.security_dir.empty()) args.insert(args.end(), {"--security", o.security_dir});
  return args;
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
  if (o.ui.enabled) {
    args.insert(args.end(), {"--ui", "--ui-port", std::to_string(o.ui.port), "--ui-address", o.ui.address, "--operator",
                             o.ui.operator_kind, "--input", o.ui.input});
    if (!o.ui.token.empty()) args.insert(args.end(), {"--ui-token", o.ui.token});
  }
  return with_security(o, std::move(args));
}

station::RunReport distributed(const RunOptions& o, const std::string& program_path, const std::string& link_path) {
  const std::string bin = o.bin_dir.empty() ? runtime::executable_dir() : o.bin_dir;
  const std::string a = std::to_string(o.domain_a), b = std::to_string(o.domain_a + 1);
  const std::string report_path = "/tmp/teleprog_run_" + std::to_string(getpid()) + ".json";
  const pid_t emulator = spawn(with_security(o, {bin + "/link_emulator", "--profile", link_path, "--domain-a", a,
                                                 "--domain-b", b, "--seed", std::to_string(o.seed), "--log-level",
                                                 "warn", "--rt-priority", "20"}));
  std::vector<std::string> remote_args = {bin + "/remote_workcell", "--scenario", o.scenario, "--domain", b,
                                          "--link", link_path, "--log-level", "warn", "--rt-priority", "20"};
  if (o.watchdog_s > 0) remote_args.insert(remote_args.end(), {"--watchdog", std::to_string(o.watchdog_s)});
  if (!o.execution_log.empty()) remote_args.insert(remote_args.end(), {"--exec-log", o.execution_log});
  const pid_t remote = spawn(with_security(o, std::move(remote_args)));
  const pid_t station_pid = spawn(station_command(o, bin, a, program_path, link_path, report_path));
  int status = 0;
  waitpid(station_pid, &status, 0);
  stop(remote);
  stop(emulator);
  station::RunReport report;
  try {
    report = station::read_report(report_path);
  } catch (const std::runtime_error&) {
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error("the station wrote no report (" + how + ")");
  }
  std::remove(report_path.c_str());
  return report;
}

/// The program the run sends: --program, else the scenario's `program:`; none for a live plan.
std::optional<std::string> program_path_of(const std::string& program, const scenario::Scenario& s) {
  if (!program.empty()) return runtime::find_project_file(program);
  if (s.program) return *s.program;
  if (s.plan) return std::nullopt;
  throw std::invalid_argument(s.source + ": the scenario has neither a plan: (a live operator) nor a program: (a "
                                         "written teleprogram), and no --program was given");
}

}  // namespace

MotionCounts count_motions(const std::vector<supervisor::TrackedCommand>& commands,
                           const supervisor::FoldedHistory& folded) {
  MotionCounts m;
  m.done = folded.motions_done;
  m.failed = folded.motions_failed;
  double total_s = folded.motion_time_s;
  std::uint64_t timed = folded.motions_timed;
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

RunInputs load_run_inputs(const std::string& scenario, const std::string& program) {
  RunInputs in;
  in.scenario_path = runtime::find_project_file(scenario);
  in.scenario = scenario::load_scenario(in.scenario_path);
  in.program_path = program_path_of(program, in.scenario);
  if (in.program_path) in.program = lang::load_program_file(*in.program_path);
  station::make_station(in.scenario, in.program, station::options_for("teleprogramming", std::nullopt, &dds::link_frame_size));
  return in;
}

std::optional<scenario::Scenario> check_scenario_file(const std::string& scenario) {
  const std::string path = runtime::find_project_file(scenario);
  const config::Document doc = config::load_file(path);
  const config::Node root = doc.root();
  if (!root.has("robot") && !root.has("plan") && !root.has("program")) return std::nullopt;
  scenario::Scenario s = scenario::load_scenario(path);
  if (s.plan || s.program) return load_run_inputs(path).scenario;
  return s;
}

/// A display's run is a live session (a person's, or the plan's scripted operator's): no
/// teleprogram to send, so only the scenario is loaded; any other run as load_run_inputs.
RunInputs inputs_of(const RunOptions& o) {
  if (!o.ui.enabled) return load_run_inputs(o.scenario, o.program);
  if (!o.program.empty()) throw std::invalid_argument("--ui drives a live session: it cannot send --program " + o.program);
  RunInputs in;
  in.scenario_path = runtime::find_project_file(o.scenario);
  in.scenario = scenario::load_scenario(in.scenario_path);
  return in;
}

/// The link of a run: the profile, its delay replaced by --delay when given.
link::LinkProfile profile_of(const RunOptions& o, const std::string& link_path) {
  link::LinkProfile profile = link::load_profile(link_path);
  if (!o.delay_s) return profile;
  if (!(*o.delay_s >= 0) || !std::isfinite(*o.delay_s)) {
    throw std::invalid_argument("the one-way delay must be finite and >= 0 s, got " + std::to_string(*o.delay_s));
  }
  if (o.mode != "in-process") throw std::invalid_argument("a replaced delay needs the in-process mode (or a profile with that delay)");
  profile.uplink.delay_s = profile.downlink.delay_s = *o.delay_s;
  profile.name += fmt::format(" @ tau {:g} s", *o.delay_s);
  return profile;
}

void check_modes(const RunOptions& o) {
  if (o.mode != "in-process" && o.mode != "distributed") {
    throw std::invalid_argument("unknown mode '" + o.mode + "' (expected distributed or in-process)");
  }
  supervisor::policy_from_name(o.policy);  // validates the name
  if (!o.security_dir.empty() && o.mode != "distributed") {
    throw std::invalid_argument("--security secures the DDS traffic of --mode distributed; an in-process run has none");
  }
  if (o.faults && o.mode != "in-process") {
    throw std::invalid_argument("injected errors can be set only in-process (else in the scenario's workcell.faults)");
  }
  ui::check_flags_without_ui(o.ui);
}

station::RunReport run_scenario(const RunOptions& o) { return run_scenario_outcome(o).report; }

RunOutcome run_scenario_outcome(const RunOptions& o) {
  check_modes(o);
  const std::string link_path = runtime::find_project_file(o.link);
  const link::LinkProfile profile = profile_of(o, link_path);
  RunInputs in = inputs_of(o);
  if (o.faults) in.scenario.workcell.faults = *o.faults;
  RunOptions resolved = o;
  resolved.scenario = in.scenario_path;
  RunOutcome outcome;
  if (o.mode == "in-process") {
    outcome = in_process(resolved, in.scenario, in.program, profile);
  } else {
    outcome.report = distributed(resolved, in.program_path.value_or(""), link_path);
  }
  station::RunReport& report = outcome.report;
  report.scenario = o.scenario;
  report.program = in.program_path ? *in.program_path : "(live: plan of " + in.scenario_path + ")";
  if (o.ui.enabled && ui::operator_for(in.scenario, o.ui.operator_kind) == ui::OperatorKind::kHuman) {
    report.program = "(live: a person at the browser, " + in.scenario_path + ")";
  }
  report.link_profile = profile.name;
  report.policy = o.policy;
  report.mode = o.mode;
  report.seed = o.seed;
  report.one_way_delay_s = profile.uplink.delay_s;
  return outcome;
}

}  // namespace teleprog::run
