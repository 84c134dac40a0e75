// dds_probe: an intruder for the DDS Security tests (tests/integration/security_test.py). Joins
// the given domains as a participant of its own (without credentials, or with a --security
// directory, e.g. one of another CA, as a link gateway: --identity link_emulator), reads every
// inter-site topic and, with --inject-every, keeps
// publishing a command stream of its own (stream 77, seq 1: a Move) on each domain, as a station
// or a link gateway would. At the end it writes what it got as JSON:
//   {"received": {"teleprog/CommandStream": N, ...},   messages of other participants, by topic
//    "commands_read": N,                                commands in the command streams it read
//    "symbols_read": ["F_contact", ...],                symbolic forces in them
//    "own_statuses": N,                                 CommandStatus about its own stream 77
//    "own_executed": N,                                 of them: started or done
//    "injected": N}                                     streams it published
// Exit status 0, 2 on bad flags.
#include "common/lang/parser.h"
#include "common/lang/wire.h"
#include "common/runtime/cli.h"
#include "common/runtime/runtime.h"
#include "idl/dds/dds_endpoint.h"
#include "idl/dds/security.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

namespace tp = teleprog;

namespace {

constexpr std::uint64_t kOwnStream = 77;
constexpr const char* kSource = "intruder";

struct Settings {
  std::vector<int> domains;
  std::string security_dir, identity = "link_emulator", dds_profile = "configs/dds/loopback.xml", out;
  double inject_every_s = 0, duration_s = 10;
};

tp::transport::CommandStream own_stream(std::uint64_t message_seq, double now_s) {
  const auto parsed = tp::lang::parse("Stream 77 seq 1 {\n  Move (<0, 0, 0.01>, 0)\n}\n");
  if (!parsed.ok()) throw std::logic_error("dds_probe: its own stream does not parse");
  tp::transport::CommandStream stream = tp::lang::to_wire(parsed.program.streams.front());
  stream.header = {kSource, message_seq, now_s};
  return stream;
}

struct Tally {
  std::map<std::string, int> received;
  int commands_read = 0, own_statuses = 0, own_executed = 0, injected = 0;
  std::set<std::string> symbols;

  void count(const tp::transport::Message& m) {
    if (tp::transport::header_of(m).source == kSource) return;  // its own, looped back
    ++received[tp::transport::topic_name(tp::transport::topic_of(m))];
    if (const auto* s = std::get_if<tp::transport::CommandStream>(&m)) {
      commands_read += static_cast<int>(s->commands.size());
      for (const auto& c : s->commands) {
        for (const auto& a : c.args) {
          for (const auto& x : a.scalars) {
            if (!x.symbol.empty()) symbols.insert(x.symbol);
          }
        }
      }
    }
    if (const auto* s = std::get_if<tp::transport::CommandStatus>(&m); s != nullptr && s->stream_id == kOwnStream) {
      using State = tp::transport::CommandStatus::State;
      ++own_statuses;
      own_executed += s->state == State::kStarted || s->state == State::kDone;
    }
  }

  nlohmann::json json() const {
    return {{"received", received}, {"commands_read", commands_read}, {"symbols_read", symbols},
            {"own_statuses", own_statuses}, {"own_executed", own_executed}, {"injected", injected}};
  }
};

std::unique_ptr<tp::dds::DdsEndpoint> join(const Settings& s, int domain) {
  tp::dds::EndpointOptions o;
  o.domain_id = domain;
  o.participant_name = "dds_probe";
  o.profiles_file = tp::runtime::find_project_file(s.dds_profile);
  o.publish = {tp::transport::Topic::kCommandStream, tp::transport::Topic::kOperatorControl};
  for (auto direction : {tp::transport::Direction::kUplink, tp::transport::Direction::kDownlink}) {
    for (auto topic : tp::dds::topics_of(direction)) o.subscribe.push_back(topic);
  }
  if (!s.security_dir.empty()) o.security = tp::dds::security_files(s.security_dir, s.identity);
  return std::make_unique<tp::dds::DdsEndpoint>(o);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds_probe: an intruder for the DDS Security tests"};
  Settings s;
  app.add_option("--domain", s.domains, "DDS domains to join")->required()->check(CLI::Range(0, 232));
  app.add_option("--security", s.security_dir, "Credentials (default: none)")->check(CLI::ExistingDirectory);
  app.add_option("--identity", s.identity, "Whose credentials in --security to use");
  app.add_option("--dds-profile", s.dds_profile, "Fast DDS XML profiles");
  app.add_option("--inject-every", s.inject_every_s, "Publish its own command stream this often [s] (0: never)");
  app.add_option("--duration", s.duration_s, "Stop after this long [s]")->check(tp::runtime::positive_number());
  app.add_option("--out", s.out, "Write the JSON summary here (default: stdout)");
  if (auto rc = tp::runtime::parse_command_line(app, argc, argv)) return *rc;
  tp::runtime::install_stop_handlers();

  std::vector<std::unique_ptr<tp::dds::DdsEndpoint>> endpoints;
  for (int domain : s.domains) endpoints.push_back(join(s, domain));
  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  double next_inject_s = 0;
  std::uint64_t message_seq = 1;
  while (!tp::runtime::stop_requested() && elapsed_s() < s.duration_s) {
    if (s.inject_every_s > 0 && elapsed_s() >= next_inject_s) {
      for (auto& e : endpoints) e->publish(own_stream(message_seq++, elapsed_s()));
      ++tally.injected;
      next_inject_s += s.inject_every_s;
    }
    for (auto& e : endpoints) {
      for (const auto& m : e->take()) tally.count(m);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::string text = tally.json().dump() + "\n";
  if (s.out.empty()) {
    std::cout << text;
  } else {
    std::ofstream(s.out) << text;
  }
  return 0;
}
