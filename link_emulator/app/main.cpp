// link_emulator: joins DDS domain A (station) and domain B (workcell) and forwards every
// inter-site topic through the link model of a profile: uplink topics A -> B, downlink B -> A,
// each delayed, rate-limited, lost, duplicated or dropped as the profile says. Publishes
// LinkStatistics to both sides. Exit status: 0 clean stop, 2 bad input (e.g. a malformed profile).
#include "common/config/config.h"
#include "common/log/log.h"
#include "common/runtime/cli.h"
#include "common/runtime/runtime.h"
#include "common/time/clock.h"
#include "idl/dds/dds_endpoint.h"
#include "link_emulator/app/emulator.h"
#include "common/link_profile/link_profile.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>

namespace tp = teleprog;
using tp::transport::Direction;
using tp::transport::Topic;

int main(int argc, char** argv) {
  CLI::App app{"link_emulator: an emulated space/acoustic link between the two sites"};
  std::string profile_path;
  int domain_a = 10;
  int domain_b = 11;
  std::uint64_t seed = 1;
  std::string stats_csv;
  double stats_period_s = 1.0;
  tp::runtime::ProcessOptions process;
  tp::runtime::add_process_flags(app, process, tp::runtime::kDdsFlags | tp::runtime::kLogFlags | tp::runtime::kDurationFlag |
                                             tp::runtime::kSecurityFlag);
  app.add_option("--profile,--link", profile_path, "Link profile YAML (configs/links/*.yaml)")->required();
  app.add_option("--domain-a", domain_a, "DDS domain of the station side")->check(CLI::Range(0, 232));
  app.add_option("--domain-b", domain_b, "DDS domain of the workcell side")->check(CLI::Range(0, 232));
  app.add_option("--seed", seed, "Seed of the loss, jitter and duplication draws")
      ->check(tp::runtime::non_negative_integer());
  app.add_option("--stats", stats_csv, "Write one CSV row per message (direction, topic, sequence, "
                                       "bytes, sent_s, delivered_s, drop_reason)");
  app.add_option("--stats-period", stats_period_s, "Seconds between LinkStatistics messages")
      ->check(tp::runtime::positive_number());
  if (auto rc = tp::runtime::parse_command_line(app, argc, argv)) return *rc;

  if (domain_a == domain_b) {
    std::fprintf(stderr, "link_emulator: --domain-a and --domain-b must differ (both %d): the two "
                         "sites never share a domain\n", domain_a);
    return 2;
  }
  std::optional<tp::link::LinkProfile> profile;
  try {
    profile = tp::link::load_profile(tp::runtime::find_project_file(profile_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_emulator: %s\n", e.what());
    return 2;
  }

  try {
    tp::runtime::start_process("link", process);
    std::unique_ptr<tp::link::StatsCsvWriter> stats;
    if (!stats_csv.empty()) stats = std::make_unique<tp::link::StatsCsvWriter>(stats_csv);
    tp::time::HostSteadyClock clock;
    tp::link_emulator::Emulator emulator(*profile, seed, clock, &tp::dds::link_frame_size);

    const std::string profiles_file = tp::runtime::find_project_file(process.dds_profile);
    std::optional<tp::dds::SecurityFiles> security;  // one identity on both domains
    if (!process.security_dir.empty()) security = tp::dds::security_files(process.security_dir, "link_emulator");
    auto options_for = [&](int domain, Direction incoming, Direction outgoing) {
      tp::dds::EndpointOptions options;
      options.domain_id = domain;
      options.participant_name = "link_emulator";
      options.profiles_file = profiles_file;
      options.subscribe = tp::dds::topics_of(incoming);
      options.publish = tp::dds::topics_of(outgoing);
      options.publish.push_back(Topic::kLinkStatistics);
      options.on_message = [&emulator](tp::transport::Message&& m) { emulator.offer(m); };
      options.security = security;
      return options;
    };
    tp::dds::DdsEndpoint side_a(options_for(domain_a, Direction::kUplink, Direction::kDownlink));
    tp::dds::DdsEndpoint side_b(options_for(domain_b, Direction::kDownlink, Direction::kUplink));
    tp::log::info("profile '{}': uplink {} s, downlink {} s one way; domains {} <-> {}",
                  profile->name, profile->uplink.delay_s, profile->downlink.delay_s, domain_a, domain_b);

    const auto deliver = [&](Direction direction, const tp::transport::Message& message) {
      (direction == Direction::kUplink ? side_b : side_a).publish(message);
    };
    const double start_s = clock.now_s();
    double next_stats_s = start_s + stats_period_s;
    std::uint64_t stats_seq = 1;
    while (!tp::runtime::should_stop(process, start_s, clock.now_s())) {
      const double now_s = clock.now_s();
      emulator.run_once(deliver, std::min(0.05, std::max(0.0, next_stats_s - now_s)));
      if (stats) {
        for (const auto& record : emulator.take_completed_records()) stats->write(record);
      }
      if (clock.now_s() >= next_stats_s) {
        for (Direction direction : {Direction::kUplink, Direction::kDownlink}) {
          auto summary = emulator.statistics(direction);
          summary.header = {"link", stats_seq++, clock.now_s()};
          side_a.publish(summary);
          side_b.publish(summary);
        }
        next_stats_s += stats_period_s;
      }
    }
    const auto leftover = emulator.shutdown();
    if (stats) {
      for (const auto& record : emulator.take_completed_records()) stats->write(record);
      for (const auto& record : leftover) stats->write(record);
      stats->flush();
    }
    for (Direction direction : {Direction::kUplink, Direction::kDownlink}) {
      const auto s = emulator.statistics(direction);
      tp::log::info("{}: offered {}, delivered {}, lost {}, queue drops {}, outage drops {}, "
                    "duplicated {}, still in flight {}",
                    s.direction, s.offered, s.delivered, s.dropped_loss, s.dropped_queue,
                    s.dropped_outage, s.duplicated, leftover.size());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_emulator: %s\n", e.what());
    return 2;
  }
}
