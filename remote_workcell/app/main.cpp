// remote_workcell: the remote site. For now (foundation issue) it joins DDS domain B, answers the
// station's Ping command streams through link_emulator and publishes sparse state.
// Exit status: 0 on a clean stop (SIGINT/SIGTERM or --duration), 2 on bad input.
#include "common/log/log.h"
#include "common/runtime/runtime.h"
#include "common/time/clock.h"
#include "common/transport/arrival_log.h"
#include "idl/dds/dds_endpoint.h"
#include "remote_workcell/app/link_responder.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

namespace tp = teleprog;

int main(int argc, char** argv) {
  CLI::App app{"remote_workcell: the teleprogrammed remote workcell"};
  int domain = 11;
  std::string dds_profile = "configs/dds/loopback.xml";
  double duration_s = 0.0;
  double state_rate_hz = 2.0;
  std::string received_csv;
  std::string log_level = "info";
  int rt_priority = 0;
  double peer_timeout_s = 30.0;
  app.add_option("--peer-timeout", peer_timeout_s, "Wait this long for the link emulator before serving")
      ->check(CLI::PositiveNumber);
  app.add_option("--domain", domain, "DDS domain of the workcell side (B)")->check(CLI::Range(0, 232));
  app.add_option("--dds-profile", dds_profile, "Fast DDS XML profiles (default: loopback only)");
  app.add_option("--duration", duration_s, "Stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--state-rate", state_rate_hz, "WorkcellState messages per second")
      ->check(CLI::PositiveNumber);
  app.add_option("--received-csv", received_csv, "Write every received message (topic, seq, times) here");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  app.add_option("--rt-priority", rt_priority,
                 "Run under SCHED_FIFO with this priority (1-99; 0: normal scheduling)")
      ->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);

  try {
    tp::log::set_component("workcell");
    tp::log::set_level(log_level);
    tp::runtime::install_stop_handlers();
    if (rt_priority > 0 && !tp::runtime::try_realtime_priority(rt_priority)) {
      tp::log::warn("cannot run under SCHED_FIFO priority {}; timing may suffer under load", rt_priority);
    }
    tp::time::HostSteadyClock clock;
    tp::dds::EndpointOptions options;
    options.domain_id = domain;
    options.participant_name = "remote_workcell";
    options.profiles_file = tp::runtime::find_project_file(dds_profile);
    options.publish = tp::dds::topics_of(tp::transport::Direction::kDownlink);
    options.subscribe = tp::dds::topics_of(tp::transport::Direction::kUplink);
    options.subscribe.push_back(tp::transport::Topic::kLinkStatistics);
    tp::dds::DdsEndpoint endpoint(options);
    tp::workcell::LinkResponder responder(1.0 / state_rate_hz);
    tp::transport::ArrivalLog arrivals;
    const double start_s = clock.now_s();
    tp::log::info("domain {}: waiting for the link emulator", domain);
    // Publishing before the emulator matched would hand it our history late (transient-local).
    if (!endpoint.wait_for_peers(peer_timeout_s)) {
      tp::log::warn("no link emulator on domain {} after {} s; serving anyway", domain, peer_timeout_s);
    }
    tp::log::info("domain {}: serving", domain);
    while (!tp::runtime::stop_requested()) {
      const double now_s = clock.now_s();
      if (duration_s > 0 && now_s - start_s >= duration_s) break;
      for (const auto& message : endpoint.take()) {
        const double received_s = clock.now_s();
        arrivals.record(message, received_s);
        for (const auto& reply : responder.on_message(message, received_s)) endpoint.publish(reply);
      }
      for (const auto& message : responder.step(now_s)) endpoint.publish(message);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    tp::log::info("stopping: {} pings answered", responder.pings_answered());
    if (!received_csv.empty()) arrivals.write_csv(received_csv);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "remote_workcell: %s\n", e.what());
    return 2;
  }
}
