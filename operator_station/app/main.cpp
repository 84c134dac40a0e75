// operator_station: the operator's site. For now (foundation issue) it checks the link: it joins
// DDS domain A, sends Ping command streams to the workcell through link_emulator, and reports
// the measured round trips. Exit status: 0 all pings answered, 1 some unanswered, 2 bad input.
#include "common/log/log.h"
#include "common/runtime/runtime.h"
#include "common/time/clock.h"
#include "common/transport/arrival_log.h"
#include "idl/dds/dds_endpoint.h"
#include "operator_station/app/link_check.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

namespace tp = teleprog;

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
  CLI11_PARSE(app, argc, argv);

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
