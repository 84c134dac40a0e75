#include "tools/run/run.h"

#include "common/lang/parser.h"
#include "common/runtime/runtime.h"
#include "common/scenario/scenario.h"
#include "common/time/clock.h"
#include "idl/dds/dds_endpoint.h"
#include "link_emulator/link/in_memory_link.h"
#include "link_emulator/link/profile.h"
#include "operator_station/app/live_session.h"
#include "operator_station/app/program_session.h"
#include "operator_station/cmdgen/command_writer.h"
#include "remote_workcell/app/workcell_runner.h"
#include "remote_workcell/sim/workcell_sim.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <signal.h>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <type_traits>

extern char** environ;

namespace teleprog::run {
namespace {

lang::Program load_program(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  const auto parsed = lang::parse(text.str(), path);
  if (!parsed.ok()) throw std::runtime_error(lang::format(parsed.diagnostics.front()));
  return parsed.program;
}

}  // namespace

double state_period_s(const link::LinkProfile& p) {
  // Sparse state (§4.8) must leave the downlink to statuses: at most a fifth of a slow link's
  // bandwidth (a state message is ~230 B on the wire), and never more often than 2 Hz.
  constexpr double kStateBits = 8.0 * (230 + 16);
  if (p.downlink.bandwidth_bps <= 0) return 0.5;
  return std::max(0.5, 5.0 * kStateBits / p.downlink.bandwidth_bps);
}

namespace {

double retransmit_timeout(const link::LinkProfile& p) {
  return 2.0 * (p.uplink.delay_s + p.downlink.delay_s) + 2.0;
}

/// The in-process loop over either station session (ProgramSession or LiveSession).
template <class Session>
station::RunReport run_in_process(const RunOptions& o, const scenario::Scenario& scenario,
                                  const link::LinkProfile& profile, time::SimulatedClock& clock,
                                  Session& session) {
  const double wall_start_s = time::SteadyClock::steady_now_s();
  link::InMemoryLink channel(profile, o.seed, clock, &dds::link_frame_size);
  workcell::RunnerOptions runner_options;
  if (scenario.robot.initial_given) runner_options.q0 = scenario.robot.q0;
  runner_options.state_period_s = state_period_s(profile);
  workcell::WorkcellRunner workcell(scenario, scenario.robot.model, runner_options);
  std::ofstream commands;
  if (!o.commands_out.empty()) {
    commands.open(o.commands_out);
    if (!commands) throw std::runtime_error("cannot write '" + o.commands_out + "'");
    session.on_stream([&](std::uint64_t id, std::uint64_t first, const std::vector<lang::Command>& c) {
      cmdgen::write_commands(commands, id, first, c);
    });
  }
  const double dt_s = workcell.physics_dt_s();
  std::uint64_t downlink_bytes = 0;
  bool link_up = false;  // as the station does: start once a workcell state came through
  while (clock.now_s() < o.max_time_s) {
    const double now_s = clock.now_s();
    for (const auto& m : channel.station().take()) {
      downlink_bytes += dds::link_frame_size(m);
      link_up = link_up || std::holds_alternative<transport::WorkcellState>(m);
      session.on_message(m, now_s);
    }
    if (link_up) {
      if (session.done()) break;
      for (const auto& m : session.step(now_s)) channel.station().publish(m);
      session.take_error();
    }
    for (const auto& m : channel.workcell().take()) {
      for (const auto& reply : workcell.on_message(m)) channel.workcell().publish(reply);
    }
    for (const auto& m : workcell.step(dt_s)) channel.workcell().publish(m);
    clock.advance_to(workcell.time_s());
  }
  station::RunReport report;
  report.summary = session.summary();
  report.downlink_bytes = downlink_bytes;
  if constexpr (std::is_same_v<Session, station::LiveSession>) {
    // Virtual-world figures: the operator's model against what really happened remotely.
    report.unwanted_collisions = session.unwanted_collisions();
    report.arm_refusals = session.arm_refusals();
    report.max_penetration_m = session.max_penetration_m();
    const geometry::Pose X_WE_remote = workcell.observe().X_WE;
    report.final_pose_error_m = geometry::translation_distance(session.virtual_X_WE(), X_WE_remote);
    report.final_pose_error_rad = geometry::rotation_angle(session.virtual_X_WE(), X_WE_remote);
    report.final_object_errors.emplace();
    const world::World& model = session.world();
    for (const auto& object : model.scene().objects) {
      if (object.fixed) continue;
      const int b = model.find_body(object.name);
      const auto truth = workcell.simulation().object(object.name);
      if (b < 0 || !truth) continue;  // absent in truth
      const geometry::Pose X_WO_model = model.body_pose(b);
      station::ObjectError e;
      e.object = object.name;
      e.position_error_m = geometry::translation_distance(X_WO_model, truth->X_WO);
      e.orientation_error_rad = geometry::rotation_angle(X_WO_model, truth->X_WO);
      for (int i = 0; i < 3; ++i) {
        e.model_xyz_m[static_cast<std::size_t>(i)] = X_WO_model.translation()(i);
        e.true_xyz_m[static_cast<std::size_t>(i)] = truth->X_WO.translation()(i);
      }
      report.final_object_errors->push_back(e);
    }
  }
  report.wall_time_s = time::SteadyClock::steady_now_s() - wall_start_s;
  return report;
}

supervisor::SupervisorConfig supervisor_config(const RunOptions& o, const link::LinkProfile& profile) {
  supervisor::SupervisorConfig c;
  c.policy = supervisor::policy_from_name(o.policy);
  c.retransmit_timeout_s = retransmit_timeout(profile);
  c.wire_size = &dds::link_frame_size;
  return c;
}

station::RunReport in_process(const RunOptions& o, const scenario::Scenario& scenario,
                              const lang::Program& program, const link::LinkProfile& profile) {
  time::SimulatedClock clock(0.0);
  station::ProgramSessionConfig config;
  config.supervisor = supervisor_config(o, profile);
  station::ProgramSession session(program, config);
  return run_in_process(o, scenario, profile, clock, session);
}

station::RunReport in_process_live(const RunOptions& o, const scenario::Scenario& scenario,
                                   const link::LinkProfile& profile) {
  time::SimulatedClock clock(0.0);
  station::LiveSessionConfig config;
  config.supervisor = supervisor_config(o, profile);
  config.environment_timeout_s = retransmit_timeout(profile);
  station::LiveSession session(scenario, config);
  return run_in_process(o, scenario, profile, clock, session);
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

station::RunReport distributed(const RunOptions& o, const std::string& program_path,
                               const std::string& link_path) {
  const std::string bin = o.bin_dir.empty() ? runtime::executable_dir() : o.bin_dir;
  const std::string a = std::to_string(o.domain_a), b = std::to_string(o.domain_a + 1);
  const std::string report_path = "/tmp/teleprog_run_" + std::to_string(getpid()) + ".json";
  const pid_t emulator = spawn({bin + "/link_emulator", "--profile", link_path, "--domain-a", a,
                                "--domain-b", b, "--seed", std::to_string(o.seed), "--log-level",
                                "warn", "--rt-priority", "20"});
  const auto profile = link::load_profile(link_path);
  const pid_t remote = spawn({bin + "/remote_workcell", "--scenario", o.scenario, "--domain", b,
                              "--state-rate", std::to_string(1.0 / state_period_s(profile)),
                              "--log-level", "warn", "--rt-priority", "20"});
  std::vector<std::string> station_args = {bin + "/operator_station", "--domain", a};
  if (!program_path.empty()) {  // else the scenario's plan drives the live session
    station_args.push_back("--program");
    station_args.push_back(program_path);
  }
  station_args.insert(station_args.end(), {"--policy", o.policy, "--link", link_path, "--scenario", o.scenario, "--seed", std::to_string(o.seed), "--report",
      report_path, "--log-level", "warn", "--rt-priority", "20",
      "--duration", std::to_string(o.max_time_s)});
  if (!o.commands_out.empty()) {
    station_args.push_back("--commands-out");
    station_args.push_back(o.commands_out);
  }
  const pid_t station_pid = spawn(station_args);
  int status = 0;
  waitpid(station_pid, &status, 0);
  stop(remote);
  stop(emulator);
  std::ifstream in(report_path);
  if (!in) throw std::runtime_error("the station wrote no report (exit status " + std::to_string(status) + ")");
  const auto j = nlohmann::json::parse(in);
  std::remove(report_path.c_str());
  station::RunReport report;
  auto& s = report.summary;
  s.success = j.at("success").get<bool>();
  if (!j.at("failure_reason").is_null()) s.failure_reason = j.at("failure_reason").get<std::string>();
  s.task_time_s = j.at("task_time_s").is_null() ? -1.0 : j.at("task_time_s").get<double>();
  s.operator_time_s = j.at("operator_time_s").get<double>();
  s.stats.commands_sent = j.at("commands_sent").get<std::uint64_t>();
  s.stats.streams_sent = j.at("streams_sent").get<std::uint64_t>();
  s.stats.commands_executed = j.at("commands_executed").get<std::uint64_t>();
  s.stats.errors_detected = j.at("errors_detected").get<std::uint64_t>();
  s.stats.recoveries = j.at("recoveries").get<std::uint64_t>();
  s.stats.mean_commands_between_errors = j.at("mean_commands_between_errors").get<double>();
  s.stats.mean_command_duration_s = j.at("mean_command_duration_s").get<double>();
  s.stats.retransmissions = j.at("retransmissions").get<std::uint64_t>();
  s.stats.uplink_bytes = j.at("uplink_bytes").get<std::uint64_t>();
  report.downlink_bytes = j.at("downlink_bytes").get<std::uint64_t>();
  if (!j.at("unwanted_collisions").is_null()) {
    report.unwanted_collisions = j.at("unwanted_collisions").get<std::uint64_t>();
    report.max_penetration_m = j.at("max_penetration_m").get<double>();
  }
  if (j.contains("arm_refusals") && !j.at("arm_refusals").is_null()) {
    report.arm_refusals = j.at("arm_refusals").get<std::uint64_t>();
  }
  if (!j.at("final_pose_error_m").is_null()) {
    report.final_pose_error_m = j.at("final_pose_error_m").get<double>();
    report.final_pose_error_rad = j.at("final_pose_error_rad").get<double>();
  }
  if (j.contains("final_object_errors") && !j.at("final_object_errors").is_null()) {
    report.final_object_errors.emplace();
    for (const auto& e : j.at("final_object_errors")) {
      station::ObjectError oe;
      oe.object = e.at("object").get<std::string>();
      oe.position_error_m = e.at("position_error_m").get<double>();
      oe.orientation_error_rad = e.at("orientation_error_rad").get<double>();
      oe.model_xyz_m = e.at("model_xyz_m").get<std::array<double, 3>>();
      oe.true_xyz_m = e.at("true_xyz_m").get<std::array<double, 3>>();
      report.final_object_errors->push_back(oe);
    }
  }
  s.stats.statuses_inferred = j.at("statuses_inferred").get<std::uint64_t>();
  report.wall_time_s = j.at("wall_time_s").get<double>();
  return report;
}

}  // namespace

bool live_session(const RunOptions& options, const scenario::Scenario& scenario) {
  return options.program.empty() && scenario.plan.has_value();
}

std::string default_program(const std::string& scenario) {
  const auto dot = scenario.rfind('.');
  return (dot == std::string::npos ? scenario : scenario.substr(0, dot)) + ".tp";
}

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
  station::RunReport report;
  std::string program_path;
  if (live_session(o, scenario)) {
    program_path = "(live: plan of " + scenario_path + ")";
    report = o.mode == "in-process" ? in_process_live(resolved, scenario, profile)
                                    : distributed(resolved, "", link_path);
  } else {
    program_path = runtime::find_project_file(o.program.empty() ? default_program(o.scenario) : o.program);
    const auto program = load_program(program_path);
    report = o.mode == "in-process" ? in_process(resolved, scenario, program, profile)
                                    : distributed(resolved, program_path, link_path);
  }
  report.scenario = o.scenario;
  report.program = program_path;
  report.link_profile = profile.name;
  report.policy = o.policy;
  report.mode = o.mode;
  report.seed = o.seed;
  report.one_way_delay_s = profile.uplink.delay_s;
  return report;
}

}  // namespace teleprog::run
