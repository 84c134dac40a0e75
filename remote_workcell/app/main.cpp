// remote_workcell: the remote site.
//   remote_workcell --scenario S                 serves DDS domain B: executes the command
//                                                streams arriving through link_emulator on the
//                                                Bullet world of the scenario's truth
//   remote_workcell --scenario S --program FILE  runs a text command program without a station,
//                                                prints per-command results (--results R.json,
//                                                --trace T.csv)
//   remote_workcell                              link check only: answers Ping streams
// Exit status: 0 clean stop / program done, 1 a program command failed or was rejected,
// 2 bad input (scenario, program, flags).
#include "common/lang/printer.h"
#include "common/lang/program_file.h"
#include "common/log/log.h"
#include "common/robot/robot_model.h"
#include "common/runtime/cli.h"
#include "common/runtime/runtime.h"
#include "common/scenario/scenario.h"
#include "common/time/clock.h"
#include "common/transport/arrival_log.h"
#include "idl/dds/site.h"
#include "remote_workcell/app/link_responder.h"
#include "remote_workcell/app/link_settings.h"
#include "remote_workcell/app/workcell_runner.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

namespace tp = teleprog;

namespace {

tp::workcell::RunnerOptions runner_options_of(const tp::scenario::Scenario& s) {
  tp::workcell::RunnerOptions o;
  // Start where the scenario says (the virtual slave starts there too); without a stated
  // configuration the runner's flange-down default is used.
  if (s.robot.initial_given) o.q0 = s.robot.q0;
  return o;
}

nlohmann::json pose_json(const tp::transport::PoseValue& p) {
  return {{"p_m", p.p_m}, {"q_wxyz", p.q_wxyz}};
}

void write_results(const std::string& path, const std::string& scenario, const std::string& program,
                   const tp::workcell::WorkcellRunner& runner) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["program"] = program;
  j["sim_time_s"] = runner.time_s();
  j["commands"] = nlohmann::json::array();
  for (const auto& r : runner.results()) {
    j["commands"].push_back({{"stream", r.stream_id}, {"seq", r.seq}, {"index", r.index},
                             {"command", r.text}, {"status", r.status},
                             {"termination", r.termination}, {"reason", r.reason},
                             {"achieved_pose", pose_json(r.achieved_pose)},
                             {"peak_wrench", r.peak_wrench}, {"final_wrench", r.final_wrench},
                             {"started_s", r.started_s}, {"finished_s", r.finished_s}});
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << j.dump(2) << "\n";
}

// Trace columns (docs/workcell.md): t_s, seq (executing command), flange position x y z [m],
// flange orientation quaternion w x y z, wrench at the sensor in S: fx fy fz [N] tx ty tz [N m].
void write_trace(std::ofstream& out, const std::vector<tp::workcell::TraceRow>& rows) {
  char line[512];
  for (const auto& r : rows) {
    const Eigen::Quaterniond q(r.X_WE.linear());
    const auto& p = r.X_WE.translation();
    std::snprintf(line, sizeof(line),
                  "%.4f,%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f\n", r.t_s,
                  static_cast<unsigned long long>(r.seq), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(),
                  r.wrench_S[0], r.wrench_S[1], r.wrench_S[2], r.wrench_S[3], r.wrench_S[4], r.wrench_S[5]);
    out << line;
  }
}

int run_program(const tp::scenario::Scenario& scenario, const tp::lang::Program& program,
                const std::string& program_path, const std::string& results_path, const std::string& trace_path,
                double max_time_s) {
  tp::workcell::WorkcellRunner runner(scenario, scenario.robot.model, runner_options_of(scenario));
  std::ofstream trace;
  if (!trace_path.empty()) {
    trace.open(trace_path);
    if (!trace) throw std::runtime_error("cannot write '" + trace_path + "'");
    trace << "t_s,seq,x_m,y_m,z_m,qw,qx,qy,qz,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm\n";
    runner.enable_trace(true);
  }
  runner.step(0.2);  // let the arm settle on its servo before the first command
  for (const auto& stream : program.streams) {
    std::uint32_t index = 0;
    for (const auto& command : stream.commands) runner.feed(stream.id, index++, command);
  }
  while (!runner.idle() && !runner.halted() && runner.time_s() < max_time_s) {
    runner.step(0.01);
    if (trace.is_open()) write_trace(trace, runner.take_trace());
  }
  runner.step(0.05);
  if (trace.is_open()) write_trace(trace, runner.take_trace());
  bool all_done = true;
  for (const auto& r : runner.results()) {
    std::printf("seq %3llu  %-9s %-14s %s%s%s\n", static_cast<unsigned long long>(r.seq), r.status.c_str(),
                r.termination.c_str(), r.text.c_str(), r.reason.empty() ? "" : "  -- ", r.reason.c_str());
    all_done = all_done && r.status == "done";
  }
  if (!runner.idle() && !runner.halted()) {
    std::printf("stopped at the time limit of %.1f s simulated\n", max_time_s);
    all_done = false;
  }
  std::printf("%zu commands, simulated %.2f s\n", runner.results().size(), runner.time_s());
  if (!results_path.empty()) write_results(results_path, scenario.source, program_path, runner);
  return all_done ? 0 : 1;
}

struct Settings {
  tp::runtime::ProcessOptions process = tp::runtime::ProcessOptions::on_domain(11);
  double state_rate_hz = 2.0;
  std::string scenario_path, program_path, results_path, trace_path, link_path, exec_log;
  double watchdog_s = 0;
  double max_time_s = 600.0;
};

void add_flags(CLI::App& app, Settings& s) {
  tp::runtime::add_process_flags(app, s.process, tp::runtime::kSiteFlags);
  app.add_option("--scenario", s.scenario_path, "Scenario YAML: the world the workcell really works in");
  app.add_option("--program", s.program_path, "Run this command-language program without a station")
      ->needs("--scenario");
  app.add_option("--results", s.results_path, "With --program: write per-command results as JSON")->needs("--program");
  app.add_option("--trace", s.trace_path, "With --program: write flange pose and wrench at the control rate")
      ->needs("--program");
  app.add_option("--max-time", s.max_time_s, "With --program: simulated-time limit [s]")
      ->check(tp::runtime::positive_number());
  app.add_option("--state-rate", s.state_rate_hz, "WorkcellState messages per second")
      ->check(tp::runtime::positive_number());
  app.add_option("--link", s.link_path,
                 "Link profile in use: what is sent is paced to its downlink, in priority order, and an "
                 "unanswered failure is repeated after its retransmit timeout");
  app.add_option("--watchdog", s.watchdog_s,
                 "Hold the robot after this many seconds without any message from the station, until the "
                 "operator resumes (0: off; pair with the station's --heartbeat)")
      ->check(tp::runtime::non_negative_number());
  app.add_option("--exec-log", s.exec_log,
                 "Execution log (appended, written before every acknowledgement and result); a restart on "
                 "it resumes without losing an acknowledged command or executing one twice");
}

/// What the workcell sends waits in the downlink queue of the link in use (unlimited without one).
tp::transport::DownlinkQueue downlink_queue(const std::optional<tp::link::LinkProfile>& link) {
  if (!link) return tp::transport::DownlinkQueue({});
  const auto format = tp::transport::frame_format_for(link->downlink.bandwidth_bps);
  return tp::transport::DownlinkQueue(tp::workcell::downlink_queue_config(
      *link, [format](const tp::transport::Message& m) { return tp::dds::link_frame_bytes(m, format); }));
}

/// Serves the link in real time: the simulation is stepped to catch up with the steady clock.
int serve(const Settings& s, const std::optional<tp::scenario::Scenario>& scenario,
          const std::optional<tp::link::LinkProfile>& link) {
  tp::time::HostSteadyClock clock;
  tp::dds::DdsEndpoint endpoint(tp::dds::site_endpoint("remote_workcell", s.process, tp::transport::Direction::kDownlink));
  std::unique_ptr<tp::workcell::WorkcellRunner> runner;
  if (scenario) {
    tp::workcell::RunnerOptions runner_options = link ? tp::workcell::runner_options_for(*link) : tp::workcell::RunnerOptions{};
    runner_options.q0 = runner_options_of(*scenario).q0;
    runner_options.state_period_s = 1.0 / s.state_rate_hz;
    runner_options.watchdog_s = s.watchdog_s;
    runner_options.execution_log = s.exec_log;
    runner_options.keep_results = false;  // serving a mission of any length: the log is the record
    runner = std::make_unique<tp::workcell::WorkcellRunner>(*scenario, scenario->robot.model, runner_options);
  }
  tp::transport::DownlinkQueue downlink = downlink_queue(link);
  tp::workcell::LinkResponder responder(1.0 / s.state_rate_hz);
  tp::transport::ArrivalLog arrivals;
  const double start_s = clock.now_s();
  const int domain = s.process.domain;
  tp::log::info("domain {}: waiting for the link emulator", domain);
  // Publishing before the emulator matched would hand it our history late (transient-local).
  if (!endpoint.wait_for_peers(s.process.peer_timeout_s)) {
    tp::log::warn("no link emulator on domain {} after {} s; serving anyway", domain, s.process.peer_timeout_s);
  }
  tp::log::info("domain {}: serving{}", domain, scenario ? " scenario " + scenario->source : " the link check");
  const double sim_origin_s = clock.now_s();
  while (!tp::runtime::should_stop(s.process, start_s, clock.now_s())) {
    const double now_s = clock.now_s();
    for (const auto& message : endpoint.take()) {
      const double received_s = clock.now_s();
      arrivals.record(message, received_s);
      auto replies = runner ? runner->on_message(message) : responder.on_message(message, received_s);
      for (auto& reply : replies) downlink.push(std::move(reply), received_s);
    }
    if (runner) {
      const double behind_s = (now_s - sim_origin_s) - runner->time_s();
      if (behind_s > runner->physics_dt_s()) {
        for (auto& message : runner->step(std::min(behind_s, 0.05))) {
          tp::transport::header_of(message).sent_s = clock.now_s();  // mission (host) clock
          downlink.push(std::move(message), clock.now_s());
        }
      }
    } else {
      for (auto& message : responder.step(now_s)) downlink.push(std::move(message), now_s);
    }
    for (const auto& message : downlink.take(clock.now_s())) endpoint.publish(message);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  tp::log::info("stopping");
  if (!s.process.received_csv.empty()) arrivals.write_csv(s.process.received_csv);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"remote_workcell: the teleprogrammed remote workcell"};
  Settings s;
  add_flags(app, s);
  if (auto rc = tp::runtime::parse_command_line(app, argc, argv)) return *rc;

  std::optional<tp::scenario::Scenario> scenario;
  std::optional<tp::lang::Program> program;
  std::optional<tp::link::LinkProfile> link;
  try {
    tp::runtime::start_process("workcell", s.process);
    if (!s.scenario_path.empty()) scenario = tp::scenario::load_scenario(tp::runtime::find_project_file(s.scenario_path));
    if (!s.link_path.empty()) link = tp::link::load_profile(tp::runtime::find_project_file(s.link_path));
    if (!s.program_path.empty()) program = tp::lang::load_program_file(s.program_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "remote_workcell: %s\n", e.what());
    return 2;
  }
  try {
    if (program) return run_program(*scenario, *program, s.program_path, s.results_path, s.trace_path, s.max_time_s);
    return serve(s, scenario, link);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "remote_workcell: %s\n", e.what());
    return 2;
  }
}
