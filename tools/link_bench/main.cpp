// link_bench: measures the real link_emulator process on loopback.
//  1. Delay accuracy: CommandStream messages at R msg/s through a pure-delay profile; reports
//     p50/p99 of |delivered - sent - expected| (ms), sent and delivered stamped in this process
//     on the host's steady clock, so both local DDS hops count against the emulator.
//  2. Throughput: messages offered faster than a configured bandwidth; reports achieved /
//     configured bit rate over the delivered messages.
// Run inside scripts/netns-run (scripts/bench does). Prints one line per figure.
// LINK_BENCH_STATS_DIR=DIR keeps the emulator's per-message CSV (link_<domain>.csv: offered and
// due times) and this side's stamps (bench_<domain>.csv: sent and received), to see which hop
// the delay error comes from.
#include "common/runtime/cli.h"
#include "common/runtime/runtime.h"
#include "common/time/clock.h"
#include "common/transport/link_frame.h"
#include "idl/dds/dds_endpoint.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

extern char** environ;

namespace {
int g_rt_priority = 20;
}

namespace tp = teleprog;
using tp::transport::Topic;

namespace {

struct Arrival {
  std::uint64_t seq;
  double sent_s;
  double received_s;
};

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

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double index = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(index));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (index - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

tp::transport::CommandStream make_message(std::uint64_t seq, double now_s, std::size_t padding) {
  tp::transport::CommandStream m;
  m.header = {"bench", seq, now_s};
  m.stream_id = seq;
  m.first_seq = seq;
  tp::transport::WireCommand c;
  c.seq = seq;
  c.op = "Ping";  // Ping (number, payload): a constant number keeps every frame the same size
  tp::transport::CommandArg number;
  number.kind = tp::transport::CommandArg::Kind::kScalar;
  number.scalars = {{0.0, ""}};
  c.args.push_back(number);
  tp::transport::CommandArg pad;
  pad.kind = tp::transport::CommandArg::Kind::kWord;
  pad.text.assign(padding, 'x');
  c.args.push_back(pad);
  m.commands.push_back(c);
  return m;
}

struct Run {
  std::vector<Arrival> arrivals;
  std::size_t sent = 0;
};

Run run(const std::string& bin, const std::string& dds_profile, const std::string& link_yaml,
        int domain_a, int domain_b, double rate_hz, double duration_s, std::size_t padding,
        double drain_s) {
  const std::string profile_path = "/tmp/teleprog_link_bench_" + std::to_string(domain_a) + ".yaml";
  std::ofstream(profile_path) << link_yaml;
  std::vector<std::string> args = {bin + "/link_emulator", "--profile", profile_path, "--domain-a",
                                   std::to_string(domain_a), "--domain-b", std::to_string(domain_b),
                                   "--log-level", "warn", "--rt-priority", std::to_string(g_rt_priority)};
  if (const char* stats = std::getenv("LINK_BENCH_STATS_DIR")) {
    args.push_back("--stats");
    args.push_back(std::string(stats) + "/link_" + std::to_string(domain_a) + ".csv");
  }
  const pid_t emulator = spawn(args);
  tp::time::HostSteadyClock clock;
  Run result;
  std::mutex mutex;
  tp::dds::EndpointOptions in;
  in.domain_id = domain_b;
  in.profiles_file = dds_profile;
  in.subscribe = {Topic::kCommandStream};
  in.on_message = [&](tp::transport::Message&& m) {
    const double now_s = clock.now_s();
    const auto& h = tp::transport::header_of(m);
    std::lock_guard<std::mutex> lock(mutex);
    result.arrivals.push_back({h.seq, h.sent_s, now_s});
  };
  tp::dds::DdsEndpoint receiver(in);
  tp::dds::EndpointOptions out;
  out.domain_id = domain_a;
  out.profiles_file = dds_profile;
  out.publish = {Topic::kCommandStream};
  tp::dds::DdsEndpoint sender(out);
  if (!sender.wait_for_peers(30) || !receiver.wait_for_peers(30)) {
    kill(emulator, SIGTERM);
    throw std::runtime_error("emulator not reachable");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double start_s = clock.now_s();
  const double period_s = 1.0 / rate_hz;
  for (std::uint64_t seq = 1;; ++seq) {
    const double due_s = start_s + static_cast<double>(seq - 1) * period_s;
    if (due_s - start_s >= duration_s) break;
    // Sleep to the due time, never spin: this thread runs SCHED_FIFO, and spinning out the last
    // 1-2 ms of every period took a whole core at 1000 msg/s from the emulator it measures (two
    // cores here), which showed as the emulator's delay error (issue 19, item 10).
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(due_s))));
    sender.publish(make_message(seq, clock.now_s(), padding));
    ++result.sent;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(drain_s));
  kill(emulator, SIGTERM);
  int status = 0;
  waitpid(emulator, &status, 0);
  std::remove(profile_path.c_str());
  std::lock_guard<std::mutex> lock(mutex);
  if (const char* stats = std::getenv("LINK_BENCH_STATS_DIR")) {
    // This side's stamps, to split the error against the emulator's (offered, due) in its CSV.
    std::ofstream csv(std::string(stats) + "/bench_" + std::to_string(domain_a) + ".csv");
    csv << "sequence,sent_s,received_s\n";
    char row[96];
    for (const auto& a : result.arrivals) {
      std::snprintf(row, sizeof(row), "%llu,%.6f,%.6f\n", static_cast<unsigned long long>(a.seq), a.sent_s,
                    a.received_s);
      csv << row;
    }
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"link_bench: delay accuracy and throughput of the real link_emulator"};
  std::string bin = tp::runtime::executable_dir();
  std::string dds_profile = "configs/dds/loopback.xml";
  double duration_s = 10;
  double slow_duration_s = 60;
  app.add_option("--bin", bin, "Directory of link_emulator");
  app.add_option("--duration", duration_s, "Seconds of traffic per delay run")->check(tp::runtime::positive_number());
  app.add_option("--slow-duration", slow_duration_s, "Seconds of traffic of the 1200 bit/s run")
      ->check(tp::runtime::positive_number());
  app.add_option("--rt-priority", g_rt_priority, "SCHED_FIFO priority of the bench and the emulator (0: off)")
      ->check(CLI::Range(0, 99));
  if (auto rc = tp::runtime::parse_command_line(app, argc, argv)) return *rc;
  if (g_rt_priority > 0 && !tp::runtime::try_realtime_priority(g_rt_priority)) {
    std::fprintf(stderr, "link_bench: SCHED_FIFO not allowed; running at normal priority\n");
    g_rt_priority = 0;
  }
  dds_profile = tp::runtime::find_project_file(dds_profile);

  const double delay_s = 0.1;
  int domain = 40;
  for (double rate : {100.0, 1000.0}) {
    const std::string yaml = "name: bench_delay\nuplink:\n  delay_s: 0.1\ndownlink:\n  delay_s: 0.1\n";
    const Run r = run(bin, dds_profile, yaml, domain, domain + 1, rate, duration_s, 16, 0.5);
    domain += 2;
    std::vector<double> error_ms;
    for (const auto& a : r.arrivals) error_ms.push_back(std::abs(a.received_s - a.sent_s - delay_s) * 1e3);
    std::printf("delay accuracy at %4.0f msg/s: %zu/%zu delivered, |error| p50 %.3f ms, p99 %.3f ms, "
                "max %.3f ms\n",
                rate, r.arrivals.size(), r.sent, percentile(error_ms, 50), percentile(error_ms, 99),
                error_ms.empty() ? NAN : *std::max_element(error_ms.begin(), error_ms.end()));
  }
  struct Case {
    double bandwidth_bps;
    double rate_hz;
    std::size_t padding;
    double duration_s;
  };
  const std::size_t framing = 8;
  for (const Case& c : {Case{1200, 4, 40, slow_duration_s}, Case{1.0e6, 1500, 60, duration_s}}) {
    char yaml[512];
    std::snprintf(yaml, sizeof(yaml),
                  "name: bench_rate\nuplink:\n  delay_s: 0.01\n  bandwidth_bps: %.1f\n"
                  "  framing_overhead_bytes: %zu\ndownlink:\n  delay_s: 0.01\n", c.bandwidth_bps,
                  framing);
    const Run r = run(bin, dds_profile, yaml, domain, domain + 1, c.rate_hz, c.duration_s, c.padding, 0.5);
    domain += 2;
    if (r.arrivals.size() < 3) {
      std::printf("throughput at %.0f bit/s: too few deliveries (%zu)\n", c.bandwidth_bps, r.arrivals.size());
      continue;
    }
    // Back-to-back deliveries: the wire bits of every message after the first arrival, between the
    // first and the last arrival, each charged as the emulator charges it (a slow link's compact
    // frame; varint sequence numbers and send times make the sizes differ message to message).
    const auto format = tp::transport::frame_format_for(c.bandwidth_bps);
    const double span_s = r.arrivals.back().received_s - r.arrivals.front().received_s;
    double bits = 0;
    for (std::size_t i = 1; i < r.arrivals.size(); ++i) {
      const auto& a = r.arrivals[i];
      bits += 8.0 * static_cast<double>(tp::dds::link_frame_bytes(make_message(a.seq, a.sent_s, c.padding), format) + framing);
    }
    const std::size_t message_bytes = tp::dds::link_frame_bytes(make_message(1, 0, c.padding), format);
    std::printf("throughput at %9.0f bit/s: %zu msgs of ~%zu+%zu bytes delivered, achieved %.1f bit/s, "
                "ratio %.4f\n",
                c.bandwidth_bps, r.arrivals.size(), message_bytes, framing, bits / span_s,
                bits / span_s / c.bandwidth_bps);
  }
  return 0;
}
