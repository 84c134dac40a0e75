// operator_station: the operator's site, on DDS domain A.
//   operator_station --program P.tp [--policy teleprogramming|move-and-wait] [--link L.yaml]
//                    [--commands-out C.tp] [--report R.json]
//       sends a written teleprogram stream by stream (paced as an operator working ahead in the
//       virtual world would close them), supervises what is in flight and reports the outcome;
//   operator_station --scenario S.yaml (with a plan:, no --program)
//       the live session: the scripted operator works in the virtual world, the station
//       generates the commands, sends and supervises them, recovers from remote errors;
//   operator_station   checks the link: Ping command streams, measured round trips.
// Exit status: 0 success (all pings answered / every command done), 1 failure, 2 bad input.
#include "common/log/log.h"
#include "common/runtime/runtime.h"
#include "common/time/clock.h"
#include "common/transport/arrival_log.h"
#include "idl/dds/dds_endpoint.h"
#include "common/lang/parser.h"
#include "link_emulator/link/profile.h"
#include "common/scenario/scenario.h"
#include "operator_station/app/link_check.h"
#include "operator_station/app/live_session.h"
#include "operator_station/app/program_session.h"
#include "operator_station/app/report.h"
#include "operator_station/cmdgen/command_writer.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>
#include <type_traits>

namespace tp = teleprog;

namespace {

double retransmit_timeout(const std::optional<tp::link::LinkProfile>& link) {
  // Two one-way delays plus margin for jitter, serialisation and the workcell's reply.
  if (!link) return 10.0;
  return 2.0 * (link->uplink.delay_s + link->downlink.delay_s) + 2.0;
}

struct RunSettings {
  std::string policy_name;
  std::optional<tp::link::LinkProfile> link;
  std::string commands_out, report_path, program_path, scenario;
  std::uint64_t seed = 1;
  double duration_s = 0;
};

tp::supervisor::SupervisorConfig supervisor_config(const RunSettings& r) {
  tp::supervisor::SupervisorConfig c;
  c.policy = tp::supervisor::policy_from_name(r.policy_name);
  c.retransmit_timeout_s = retransmit_timeout(r.link);
  c.wire_size = &tp::dds::link_frame_size;
  return c;
}

// Runs a station session (a written teleprogram, or the live operator of a scenario's plan) over
// the endpoint until it is done, then prints and writes its report.
template <class Session>
int run_session(tp::dds::DdsEndpoint& endpoint, const tp::time::Clock& clock, Session& session,
                const RunSettings& r) {
  const double wall_start_s = tp::time::SteadyClock::steady_now_s();
  const auto& commands_out = r.commands_out;
  const auto& report_path = r.report_path;
  const auto& link = r.link;
  const double duration_s = r.duration_s;
  std::ofstream commands;
  if (!commands_out.empty()) {
    commands.open(commands_out);
    if (!commands) throw std::runtime_error("cannot write '" + commands_out + "'");
    session.on_stream([&](std::uint64_t id, std::uint64_t first, const std::vector<tp::lang::Command>& c) {
      tp::cmdgen::write_commands(commands, id, first, c);
    });
  }
  std::uint64_t downlink_bytes = 0;
  std::optional<tp::transport::WorkcellState> last_state;
  const double start_s = clock.now_s();
  while (!tp::runtime::stop_requested() && !session.done()) {
    const double now_s = clock.now_s();
    if (duration_s > 0 && now_s - start_s >= duration_s) break;
    for (const auto& message : session.step(now_s)) endpoint.publish(message);
    for (const auto& message : endpoint.take()) {
      if (tp::transport::topic_of(message) != tp::transport::Topic::kLinkStatistics) {
        downlink_bytes += tp::dds::serialized_size(message);
      }
      if (const auto* state = std::get_if<tp::transport::WorkcellState>(&message)) last_state = *state;
      session.on_message(message, clock.now_s());
      if (const auto* alert = std::get_if<tp::transport::Alert>(&message)) {
        std::printf("ALERT %s: %s\n", alert->code.c_str(), alert->message.c_str());
      }
    }
    if (auto error = session.take_error()) {
      std::printf("remote error at seq %llu (%s): %s; %zu command(s) will not run\n",
                  static_cast<unsigned long long>(error->seq), error->op.c_str(), error->reason.c_str(),
                  error->dropped.size());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  for (const auto& c : session.supervisor().commands()) {
    std::printf("seq %3llu stream %2llu  %-9s %-14s %s\n", static_cast<unsigned long long>(c.seq),
                static_cast<unsigned long long>(c.stream_id), tp::supervisor::state_name(c.state),
                c.termination.c_str(), c.reason.c_str());
  }
  tp::station::RunReport report;
  report.scenario = r.scenario;
  report.program = r.program_path;
  report.link_profile = link ? link->name : "";
  report.policy = r.policy_name;
  report.mode = "distributed";
  report.seed = r.seed;
  report.one_way_delay_s = link ? link->uplink.delay_s : 0.0;
  report.summary = session.summary();
  report.downlink_bytes = downlink_bytes;
  if constexpr (std::is_same_v<Session, tp::station::LiveSession>) {
    report.unwanted_collisions = session.unwanted_collisions();
    report.arm_refusals = session.arm_refusals();
    report.max_penetration_m = session.max_penetration_m();
    if (last_state) {
      // The remote flange as last reported against the virtual wrist.
      const auto& p = last_state->X_WE;
      const tp::geometry::Pose X_WE_remote = tp::geometry::make_pose(
          Eigen::Quaterniond(p.q_wxyz[0], p.q_wxyz[1], p.q_wxyz[2], p.q_wxyz[3]).toRotationMatrix(),
          Eigen::Vector3d(p.p_m[0], p.p_m[1], p.p_m[2]));
      report.final_pose_error_m = tp::geometry::translation_distance(session.virtual_X_WE(), X_WE_remote);
      report.final_pose_error_rad = tp::geometry::rotation_angle(session.virtual_X_WE(), X_WE_remote);
    }
  }
  report.wall_time_s = tp::time::SteadyClock::steady_now_s() - wall_start_s;
  const auto& s = report.summary;
  std::printf("%s: task time %.2f s (operator %.2f s), %llu commands in %llu streams, %llu executed, "
              "%llu errors, %llu recoveries, uplink %llu B, downlink %llu B\n",
              s.success ? "success" : ("failed (" + s.failure_reason + ")").c_str(), s.task_time_s,
              s.operator_time_s, static_cast<unsigned long long>(s.stats.commands_sent),
              static_cast<unsigned long long>(s.stats.streams_sent),
              static_cast<unsigned long long>(s.stats.commands_executed),
              static_cast<unsigned long long>(s.stats.errors_detected),
              static_cast<unsigned long long>(s.stats.recoveries),
              static_cast<unsigned long long>(s.stats.uplink_bytes),
              static_cast<unsigned long long>(downlink_bytes));
  if (!report_path.empty()) {
    tp::station::write_report(report_path, report);
    std::printf("report: %s\n", report_path.c_str());
  }
  return s.success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"operator_station: the teleprogramming operator station"};
  int domain = 10;
  std::string dds_profile = "configs/dds/loopback.xml";
  double duration_s = 0.0;
  double peer_timeout_s = 30.0;
  std::string received_csv;
  std::string log_level = "info";
  int rt_priority = 0;
  tp::station::LinkCheckConfig check;
  app.add_option("--domain", domain, "DDS domain of the station side (A)")->check(CLI::Range(0, 232));
  app.add_option("--dds-profile", dds_profile, "Fast DDS XML profiles (default: loopback only)");
  app.add_option("--duration", duration_s, "Stop after this many seconds (0: when done)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pings", check.pings, "Ping command streams to send")->check(CLI::PositiveNumber);
  app.add_option("--ping-period", check.period_s, "Seconds between pings")->check(CLI::PositiveNumber);
  app.add_option("--retransmit-timeout", check.retransmit_timeout_s,
                 "Resend an unacknowledged stream after this many seconds")
      ->check(CLI::PositiveNumber);
  app.add_option("--peer-timeout", peer_timeout_s,
                 "Give up if the emulator and the workcell are not reachable within this time")
      ->check(CLI::PositiveNumber);
  app.add_option("--received-csv", received_csv, "Write every received message (topic, seq, times) here");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  app.add_option("--rt-priority", rt_priority,
                 "Run under SCHED_FIFO with this priority (1-99; 0: normal scheduling)")
      ->check(CLI::Range(0, 99));
  std::string program_path, policy_name = "teleprogramming", link_path, commands_out, report_path;
  std::string scenario_path;
  std::uint64_t seed = 1;
  double operator_speed = 0.05;
  app.add_option("--program", program_path, "Send this command-language program (a teleprogram)");
  app.add_option("--policy", policy_name, "teleprogramming (stream continuously) or move-and-wait")
      ->check(CLI::IsMember({"teleprogramming", "move-and-wait"}));
  app.add_option("--link", link_path, "Link profile in use (for the retransmit timeout and the report)");
  app.add_option("--commands-out", commands_out, "Write the text of every uplinked stream here");
  app.add_option("--report", report_path, "Write the run report (docs/report_schema.md) here");
  app.add_option("--scenario", scenario_path,
                 "Scenario YAML; without --program its plan: drives a live scripted operator");
  app.add_option("--seed", seed, "Run seed recorded in the report");
  app.add_option("--operator-speed", operator_speed, "Operator pace in the virtual world [m/s]")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  std::optional<tp::lang::Program> program;
  std::optional<tp::scenario::Scenario> live_scenario;  // a scenario with a plan: the live operator
  std::optional<tp::link::LinkProfile> link_profile;
  try {
    if (!link_path.empty()) link_profile = tp::link::load_profile(tp::runtime::find_project_file(link_path));
    if (!program_path.empty()) {
      std::ifstream in(program_path);
      if (!in) throw std::runtime_error(program_path + ": cannot open file");
      std::stringstream text;
      text << in.rdbuf();
      const auto parsed = tp::lang::parse(text.str(), program_path);
      if (!parsed.ok()) {
        for (const auto& d : parsed.diagnostics) std::fprintf(stderr, "%s\n", tp::lang::format(d).c_str());
        return 2;
      }
      program = parsed.program;
    } else if (!scenario_path.empty()) {
      auto scenario = tp::scenario::load_scenario(tp::runtime::find_project_file(scenario_path));
      if (scenario.plan) live_scenario = std::move(scenario);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "operator_station: %s\n", e.what());
    return 2;
  }

  try {
    tp::log::set_component("station");
    tp::log::set_level(log_level);
    tp::runtime::install_stop_handlers();
    if (rt_priority > 0 && !tp::runtime::try_realtime_priority(rt_priority)) {
      tp::log::warn("cannot run under SCHED_FIFO priority {}; timing may suffer under load", rt_priority);
    }
    tp::time::HostSteadyClock clock;  // stamps comparable across the processes of this host
    tp::dds::EndpointOptions options;
    options.domain_id = domain;
    options.participant_name = "operator_station";
    options.profiles_file = tp::runtime::find_project_file(dds_profile);
    options.publish = tp::dds::topics_of(tp::transport::Direction::kUplink);
    options.subscribe = tp::dds::topics_of(tp::transport::Direction::kDownlink);
    options.subscribe.push_back(tp::transport::Topic::kLinkStatistics);
    tp::dds::DdsEndpoint endpoint(options);
    tp::station::LinkCheck link_check(check);
    tp::transport::ArrivalLog arrivals;

    const double start_s = clock.now_s();
    tp::log::info("domain {}: waiting for the link emulator", domain);
    if (!endpoint.wait_for_peers(peer_timeout_s)) {
      tp::log::error("no link emulator on domain {} after {} s", domain, peer_timeout_s);
      return 1;
    }
    // The first workcell state through the link proves the whole path (both emulator sides
    // matched), so no ping is held back by DDS discovery and every delay measured is the link's.
    bool path_up = false;
    while (!path_up && !tp::runtime::stop_requested() && clock.now_s() - start_s < peer_timeout_s) {
      for (const auto& message : endpoint.take()) {
        arrivals.record(message, clock.now_s());
        path_up = path_up || std::holds_alternative<tp::transport::WorkcellState>(message);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (!path_up) {
      tp::log::error("no workcell state through the link after {} s: is remote_workcell running?",
                     peer_timeout_s);
      return 1;
    }
    tp::log::info("link up after {:.3f} s", clock.now_s() - start_s);
    RunSettings settings{policy_name, link_profile, commands_out, report_path, program_path,
                         scenario_path, seed, duration_s};
    if (program) {
      tp::station::ProgramSessionConfig config;
      config.supervisor = supervisor_config(settings);
      config.operator_speed_m_per_s = operator_speed;
      tp::station::ProgramSession session(*program, config);
      return run_session(endpoint, clock, session, settings);
    }
    if (live_scenario) {
      tp::station::LiveSessionConfig config;
      config.supervisor = supervisor_config(settings);
      config.environment_timeout_s = retransmit_timeout(link_profile);
      tp::station::LiveSession session(*live_scenario, config);
      settings.program_path = "(live: plan of " + scenario_path + ")";
      return run_session(endpoint, clock, session, settings);
    }
    while (!tp::runtime::stop_requested() && !link_check.done()) {
      const double now_s = clock.now_s();
      if (duration_s > 0 && now_s - start_s >= duration_s) break;
      for (const auto& message : link_check.step(now_s)) endpoint.publish(message);
      for (const auto& message : endpoint.take()) {
        const double received_s = clock.now_s();
        arrivals.record(message, received_s);
        const std::size_t answered = link_check.round_trips_s().size();
        link_check.on_message(message, received_s);
        if (link_check.round_trips_s().size() > answered) {
          std::printf("ping %zu: round trip %.3f s\n", answered + 1, link_check.round_trips_s().back());
          std::fflush(stdout);
        }
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const auto& rtts = link_check.round_trips_s();
    if (!rtts.empty()) {
      std::printf("round trip over %zu pings: median %.3f s (min %.3f, max %.3f); %llu state messages, "
                  "%llu retransmissions\n",
                  rtts.size(), tp::station::median(rtts), *std::min_element(rtts.begin(), rtts.end()),
                  *std::max_element(rtts.begin(), rtts.end()),
                  static_cast<unsigned long long>(link_check.states_received()),
                  static_cast<unsigned long long>(link_check.retransmissions()));
    }
    if (!received_csv.empty()) arrivals.write_csv(received_csv);
    if (!link_check.done()) {
      std::printf("%d of %d pings unanswered\n", link_check.pings_sent() - static_cast<int>(rtts.size()),
                  check.pings);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "operator_station: %s\n", e.what());
    return 2;
  }
}
