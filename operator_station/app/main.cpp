// operator_station: the operator's site, on DDS domain A.
//   operator_station --program P.tp [--policy teleprogramming|move-and-wait] [--link L.yaml]
//                    [--commands-out C.tp] [--report R.json]
//       sends a written teleprogram stream by stream (paced as an operator working ahead in the
//       virtual world would close them), supervises what is in flight and reports the outcome;
//   operator_station --scenario S.yaml (with a plan:, no --program)
//       the live session: the scripted operator works in the virtual world, the station
//       generates the commands, sends and supervises them, recovers from remote errors;
//   operator_station --scenario S.yaml --ui [--ui-port 8080] [--ui-address 127.0.0.1] [--ui-token T]
//                    [--operator auto|human|scripted] [--input browser|spacemouse]
//       the live session shown in a browser (docs/ui_protocol.md): without a plan: (or with
//       --operator human) the person at the browser is the operator, else the browsers watch;
//   operator_station   checks the link: Ping command streams, measured round trips.
// Exit status: 0 success (all pings answered / every command done), 1 failure, 2 bad input.
#include "common/lang/program_file.h"
#include "common/link_profile/link_profile.h"
#include "common/log/log.h"
#include "common/runtime/cli.h"
#include "common/runtime/runtime.h"
#include "common/scenario/scenario.h"
#include "common/time/clock.h"
#include "common/transport/arrival_log.h"
#include "idl/dds/site.h"
#include "operator_station/app/link_check.h"
#include "operator_station/app/report.h"
#include "operator_station/app/station_driver.h"
#include "operator_station/cmdgen/command_writer.h"
#include "operator_station/session/model_updates.h"
#include "operator_station/ui/ui_flags.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <thread>

namespace tp = teleprog;

namespace {

constexpr auto kTickPause = std::chrono::microseconds(200);

struct Settings {
  tp::runtime::ProcessOptions process = tp::runtime::ProcessOptions::on_domain(10);
  tp::station::LinkCheckConfig check;
  std::string program_path, policy = "teleprogramming", link_path, commands_out, report_path, scenario_path;
  std::uint64_t seed = 1;
  double operator_speed_m_per_s = 0.05;
  tp::ui::UiOptions ui;  // --ui and its flags (add_ui_flags)
  double heartbeat_s = 0;
};

/// What the flags name, loaded and checked before anything starts.
struct Inputs {
  std::optional<tp::link::LinkProfile> link;
  std::optional<tp::lang::Program> program;
  std::optional<tp::scenario::Scenario> scenario;
};

void add_flags(CLI::App& app, Settings& s) {
  tp::runtime::add_process_flags(app, s.process, tp::runtime::kSiteFlags);
  app.add_option("--pings", s.check.pings, "Ping command streams to send")->check(tp::runtime::positive_number());
  app.add_option("--ping-period", s.check.period_s, "Seconds between pings")->check(tp::runtime::positive_number());
  app.add_option("--retransmit-timeout", s.check.retransmit_timeout_s,
                 "Link check: resend an unacknowledged stream after this many seconds")
      ->check(tp::runtime::positive_number());
  app.add_option("--program", s.program_path, "Send this command-language program (a teleprogram)");
  app.add_option("--policy", s.policy, "teleprogramming (stream continuously) or move-and-wait")
      ->check(CLI::IsMember({"teleprogramming", "move-and-wait"}));
  app.add_option("--link", s.link_path, "Link profile in use (for the retransmit timeout and the report)");
  app.add_option("--commands-out", s.commands_out, "Write the text of every uplinked stream here");
  app.add_option("--report", s.report_path, "Write the run report (docs/report_schema.md) here");
  app.add_option("--scenario", s.scenario_path, "Scenario YAML; without --program its plan: drives a live scripted operator");
  app.add_option("--seed", s.seed, "Run seed recorded in the report")->check(tp::runtime::non_negative_integer());
  app.add_option("--operator-speed", s.operator_speed_m_per_s, "Operator pace in the virtual world [m/s]")
      ->check(tp::runtime::positive_number());
  app.add_option("--heartbeat", s.heartbeat_s,
                 "Ping the workcell after this many seconds without another message (its --watchdog; 0: off)")
      ->check(tp::runtime::non_negative_number());
}

/// The station's options for the link in use, with the heartbeat that keeps the workcell's
/// watchdog quiet.
tp::station::StationOptions station_options(const Settings& s, const Inputs& in) {
  auto options = tp::station::options_for(s.policy, in.link, &tp::dds::link_frame_size);
  options.supervisor.heartbeat_s = s.heartbeat_s;
  // Increasing across restarts of this process: a restarted station joins the mission with a
  // higher incarnation than the one before (OperatorControl kResync).
  options.incarnation = static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                       std::chrono::system_clock::now().time_since_epoch())
                                                       .count());
  return options;
}

// ---- the browser display (issue 17): --ui and its flags (operator_station/ui/ui_flags.h) ----
/// The display's live station, or nothing without --ui. @throws std::exception naming the flag.
std::optional<tp::ui::UiRun> start_display(const Settings& s, const Inputs& in) {
  tp::ui::check_flags_without_ui(s.ui);
  if (!s.ui.enabled) return std::nullopt;
  if (!in.scenario) throw std::invalid_argument("--ui needs --scenario (the live session it shows)");
  if (in.program) throw std::invalid_argument("--ui shows a live session: it cannot send --program " + s.program_path);
  tp::link::LinkProfile link;
  if (in.link) link = *in.link;
  else link.name = "(no --link given)";
  auto run = tp::ui::start_ui(*in.scenario, station_options(s, in), link, s.ui);
  std::printf("the station's display: open %s in a browser\n", run.server->url().c_str());
  std::fflush(stdout);
  return run;
}
// ---- end of the display's flags ----

/// @throws std::exception naming the file and field at fault.
Inputs load_inputs(const Settings& s) {
  Inputs in;
  if (!s.link_path.empty()) in.link = tp::link::load_profile(tp::runtime::find_project_file(s.link_path));
  if (!s.scenario_path.empty()) in.scenario = tp::scenario::load_scenario(tp::runtime::find_project_file(s.scenario_path));
  if (!s.program_path.empty()) {
    in.program = tp::lang::load_program_file(s.program_path);
  } else if (in.scenario && !in.scenario->plan && !s.ui.enabled) {
    in.scenario.reset();  // a scenario without a plan and no program: the link check
  }
  return in;
}

/// The emulator's writers are transient-local: a station that starts while the workcell is at work
/// (a restarted one) is first handed the last messages the link delivered before it, the newest
/// workcell state last. They come in one burst on matching; takes them until the link has been
/// quiet for 0.1 s (at most 1 s), so that the station sees where the mission stands before it acts.
void take_history(tp::dds::DdsEndpoint& endpoint, const tp::time::Clock& clock, tp::transport::ArrivalLog& arrivals,
                  std::vector<tp::transport::Message>& taken) {
  const double start_s = clock.now_s();
  double last_s = start_s;
  while (!tp::runtime::stop_requested() && clock.now_s() - last_s < 0.1 && clock.now_s() - start_s < 1.0) {
    for (auto& message : endpoint.take()) {
      arrivals.record(message, clock.now_s());
      taken.push_back(std::move(message));
      last_s = clock.now_s();
    }
    std::this_thread::sleep_for(kTickPause);
  }
}

/// Waits for the emulator to match, then for the first workcell state through the link: it proves
/// the whole path (both emulator sides matched), so no message is held back by DDS discovery and
/// every delay measured is the link's. Returns what came through the link up to and including
/// that state (the station must see it before it acts: it says whether the mission is already
/// under way), nullopt when the link did not come up.
std::optional<std::vector<tp::transport::Message>> wait_for_link(tp::dds::DdsEndpoint& endpoint,
                                                                 const tp::time::Clock& clock,
                                                                 const tp::runtime::ProcessOptions& p,
                                                                 tp::transport::ArrivalLog& arrivals) {
  const double start_s = clock.now_s();
  tp::log::info("domain {}: waiting for the link emulator", p.domain);
  if (!endpoint.wait_for_peers(p.peer_timeout_s)) {
    tp::log::error("no link emulator on domain {} after {} s", p.domain, p.peer_timeout_s);
    return std::nullopt;
  }
  std::vector<tp::transport::Message> taken;
  while (!tp::runtime::stop_requested() && clock.now_s() - start_s < p.peer_timeout_s) {
    for (auto& message : endpoint.take()) {
      arrivals.record(message, clock.now_s());
      const bool state = std::holds_alternative<tp::transport::WorkcellState>(message);
      taken.push_back(std::move(message));
      if (state) {
        tp::log::info("link up after {:.3f} s", clock.now_s() - start_s);
        take_history(endpoint, clock, arrivals, taken);
        return taken;
      }
    }
    std::this_thread::sleep_for(kTickPause);
  }
  tp::log::error("no workcell state through the link after {} s: is remote_workcell running?", p.peer_timeout_s);
  return std::nullopt;
}

void print_commands(const std::vector<tp::supervisor::TrackedCommand>& commands,
                    const tp::supervisor::FoldedHistory& folded) {
  if (folded.commands > 0) {
    std::printf("(%llu earlier commands, through seq %llu, all final: folded)\n",
                static_cast<unsigned long long>(folded.commands), static_cast<unsigned long long>(folded.through_seq));
  }
  for (const auto& c : commands) {
    std::printf("seq %3llu stream %2llu  %-9s %-14s %s\n", static_cast<unsigned long long>(c.seq),
                static_cast<unsigned long long>(c.stream_id), tp::supervisor::state_name(c.state), c.termination.c_str(),
                c.reason.c_str());
  }
}

void print_error(const tp::supervisor::RemoteError& e) {
  std::printf("remote error at seq %llu (%s): %s; %zu command(s) will not run\n", static_cast<unsigned long long>(e.seq),
              e.op.c_str(), e.reason.c_str(), e.dropped.size());
}

/// Runs the station over the endpoint until it is done, then prints and writes its report.
int run_station(tp::dds::DdsEndpoint& endpoint, const tp::time::Clock& clock, tp::station::Station& station,
                const Settings& s, const Inputs& in, tp::transport::ArrivalLog& arrivals,
                std::vector<tp::transport::Message> first) {
  const double wall_start_s = tp::time::SteadyClock::steady_now_s();
  std::ofstream commands;
  if (!s.commands_out.empty()) {
    commands.open(s.commands_out);
    if (!commands) throw std::runtime_error("cannot write '" + s.commands_out + "'");
  }
  std::uint64_t downlink_bytes = 0;
  const auto downlink_format = in.link ? tp::transport::frame_format_for(in.link->downlink.bandwidth_bps)
                                       : tp::transport::FrameFormat::kFull;
  std::optional<tp::transport::WorkcellState> last_state;
  const double start_s = clock.now_s();
  const auto receive = [&](const tp::transport::Message& message) {
    if (tp::transport::topic_of(message) != tp::transport::Topic::kLinkStatistics) {
      downlink_bytes += tp::dds::link_frame_bytes(message, downlink_format);
    }
    if (const auto* state = std::get_if<tp::transport::WorkcellState>(&message)) last_state = *state;
    if (const auto* alert = std::get_if<tp::transport::Alert>(&message)) {
      std::printf("ALERT %s: %s\n", alert->code.c_str(), alert->message.c_str());
    }
    station.receive(message, clock.now_s());
  };
  for (const auto& message : first) receive(message);  // wait_for_link's (recorded there)
  while (!tp::runtime::should_stop(s.process, start_s, clock.now_s()) && !station.done()) {
    for (const auto& message : endpoint.take()) {
      arrivals.record(message, clock.now_s());
      receive(message);
    }
    for (const auto& message : station.tick(clock.now_s())) endpoint.publish(message);
    for (const auto& stream : station.take_streams()) {
      if (commands.is_open()) tp::cmdgen::write_commands(commands, stream.id, stream.first_seq, stream.commands);
    }
    if (auto error = station.take_error()) print_error(*error);
    std::this_thread::sleep_for(kTickPause);
  }
  print_commands(station.commands(), station.folded());
  tp::station::RunReport report;
  report.scenario = s.scenario_path;
  report.program = in.program ? s.program_path : "(live: plan of " + s.scenario_path + ")";
  if (s.ui.enabled && tp::ui::operator_for(*in.scenario, s.ui.operator_kind) == tp::ui::OperatorKind::kHuman) {
    report.program = "(live: a person at the browser, " + s.scenario_path + ")";
  }
  report.link_profile = in.link ? in.link->name : "";
  report.policy = s.policy;
  report.mode = "distributed";
  report.seed = s.seed;
  report.one_way_delay_s = in.link ? in.link->uplink.delay_s : 0.0;
  report.downlink_bytes = downlink_bytes;
  station.fill(report);
  // The remote flange as last reported against the virtual wrist.
  if (last_state) tp::station::fill_final_pose(station, tp::session::to_pose(last_state->X_WE), report);
  report.wall_time_s = tp::time::SteadyClock::steady_now_s() - wall_start_s;
  std::fputs(tp::station::summary_text(report).c_str(), stdout);
  if (!s.report_path.empty()) {
    tp::station::write_report(s.report_path, report);
    std::printf("report: %s\n", s.report_path.c_str());
  }
  return report.summary.success ? 0 : 1;
}

int run_link_check(tp::dds::DdsEndpoint& endpoint, const tp::time::Clock& clock, const Settings& s,
                   tp::transport::ArrivalLog& arrivals) {
  tp::station::LinkCheck link_check(s.check);
  const double start_s = clock.now_s();
  while (!tp::runtime::should_stop(s.process, start_s, clock.now_s()) && !link_check.done()) {
    for (const auto& message : link_check.step(clock.now_s())) endpoint.publish(message);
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
    std::this_thread::sleep_for(kTickPause);
  }
  const auto& rtts = link_check.round_trips_s();
  if (!rtts.empty()) {
    std::printf("round trip over %zu pings: median %.3f s (min %.3f, max %.3f); %llu state messages, "
                "%llu retransmissions\n",
                rtts.size(), tp::station::median(rtts), *std::min_element(rtts.begin(), rtts.end()),
                *std::max_element(rtts.begin(), rtts.end()), static_cast<unsigned long long>(link_check.states_received()),
                static_cast<unsigned long long>(link_check.retransmissions()));
  }
  if (!link_check.done()) {
    std::printf("%d of %d pings unanswered\n", link_check.pings_sent() - static_cast<int>(rtts.size()), s.check.pings);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"operator_station: the teleprogramming operator station"};
  Settings s;
  add_flags(app, s);
  tp::ui::add_ui_flags(app, s.ui);
  if (auto rc = tp::runtime::parse_command_line(app, argc, argv)) return *rc;

  Inputs in;
  std::unique_ptr<tp::station::Station> station;
  std::optional<tp::ui::UiRun> display;
  try {
    in = load_inputs(s);
    if (in.link) s.check.uplink = {in.link->uplink.bandwidth_bps, in.link->uplink.framing_overhead_bytes};
    display = start_display(s, in);
    if (!display && (in.program || in.scenario)) {
      station = tp::station::make_station(in.scenario ? *in.scenario : tp::scenario::Scenario{}, in.program,
                                          station_options(s, in));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "operator_station: %s\n", e.what());
    return 2;
  }

  try {
    tp::runtime::start_process("station", s.process);
    tp::time::HostSteadyClock clock;  // stamps comparable across the processes of this host
    tp::dds::DdsEndpoint endpoint(tp::dds::site_endpoint("operator_station", s.process, tp::transport::Direction::kUplink));
    tp::transport::ArrivalLog arrivals;
    auto first = wait_for_link(endpoint, clock, s.process, arrivals);
    if (!first) return 1;
    tp::station::Station* live = display ? display->station.get() : station.get();
    const int rc = live ? run_station(endpoint, clock, *live, s, in, arrivals, std::move(*first))
                        : run_link_check(endpoint, clock, s, arrivals);
    if (display) {  // the browsers see the end
      display->station->conclude(clock.now_s());
      display->server->flush(2.0);
    }
    if (!s.process.received_csv.empty()) arrivals.write_csv(s.process.received_csv);
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "operator_station: %s\n", e.what());
    return 2;
  }
}
