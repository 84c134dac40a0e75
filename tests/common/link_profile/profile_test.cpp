#include "common/link_profile/link_profile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

namespace teleprog::link {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const config::Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string parse_error(const std::string& text) {
  return error_of([&] { parse_profile(config::load_string(text, "bad.yaml").root()); });
}

const std::string kMinimal =
    "name: x\n"
    "uplink: {delay_s: 1}\n"
    "downlink: {delay_s: 2}\n";

fs::path links_dir() { return fs::path(TELEPROG_SOURCE_DIR) / "configs" / "links"; }

TEST(LinkProfile, EveryShippedProfileLoadsAndIsNamedAfterItsFile) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(links_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    LinkProfile profile;
    ASSERT_NO_THROW(profile = load_profile(entry.path().string()));
    EXPECT_EQ(profile.name, entry.path().stem().string());
    EXPECT_FALSE(profile.description.empty());
    names.insert(profile.name);
  }
  for (const char* required :
       {"lan", "leo_tdrss", "earth_moon", "acoustic_1mile", "seed_tau10", "test_short"}) {
    EXPECT_EQ(names.count(required), 1u) << required;
  }
}

std::string profile_path(const std::string& name) {
  return (links_dir() / (name + ".yaml")).string();
}

TEST(LinkProfile, ShippedProfilesCarryTheSeedNumbers) {
  const LinkProfile moon = load_profile(profile_path("earth_moon"));
  EXPECT_EQ(moon.uplink.delay_s, 1.28);
  EXPECT_EQ(moon.downlink.delay_s, 1.28);
  EXPECT_EQ(moon.uplink.jitter.distribution, JitterSpec::Distribution::kNone);
  EXPECT_EQ(stationary_loss_rate(moon.uplink.loss), 0.0);

  const LinkProfile tau = load_profile(profile_path("seed_tau10"));
  EXPECT_EQ(tau.uplink.delay_s, 10.0);
  EXPECT_EQ(tau.downlink.delay_s, 10.0);

  // 1609 m at 1460 m/s; the file keeps 8 significant digits.
  const LinkProfile acoustic = load_profile(profile_path("acoustic_1mile"));
  EXPECT_NEAR(acoustic.uplink.delay_s, 1609.0 / 1460.0, 1e-7);
  EXPECT_GE(acoustic.uplink.bandwidth_bps, 80.0);
  EXPECT_LE(acoustic.uplink.bandwidth_bps, 5400.0);
  EXPECT_GT(acoustic.uplink.loss.probability, 0.0);
  EXPECT_TRUE(acoustic.uplink.loss.burst.has_value());
  EXPECT_GT(acoustic.uplink.queue.limit_messages, 0u);

  // Seed §2.4: LEO round trips are 2-8 s. Bounds of delay + jitter both ways.
  const LinkProfile leo = load_profile(profile_path("leo_tdrss"));
  ASSERT_EQ(leo.uplink.jitter.distribution, JitterSpec::Distribution::kUniform);
  const double rt_min = leo.uplink.delay_s + leo.downlink.delay_s;
  const double rt_max = rt_min + leo.uplink.jitter.scale_s + leo.downlink.jitter.scale_s;
  EXPECT_GE(rt_min, 2.0);
  EXPECT_LE(rt_max, 8.0);

  const LinkProfile lan = load_profile(profile_path("lan"));
  EXPECT_NEAR(lan.uplink.delay_s, 0.0005, 1e-12);
  EXPECT_EQ(lan.uplink.bandwidth_bps, 100.0e6);
}

TEST(LinkProfile, ParsesEveryField) {
  const std::string text =
      "name: full\n"
      "description: all fields\n"
      "uplink:\n"
      "  delay_s: 1.5\n"
      "  jitter: {distribution: normal, scale_s: 0.2, allow_reorder: true}\n"
      "  bandwidth_bps: 9600\n"
      "  framing_overhead_bytes: 12\n"
      "  queue: {limit_bytes: 4096, limit_messages: 8, policy: drop_oldest}\n"
      "  loss:\n"
      "    probability: 0.02\n"
      "    burst: {p_good_to_bad: 0.1, p_bad_to_good: 0.4, loss_in_good: 0.01, loss_in_bad: 0.9}\n"
      "  duplicate_probability: 0.03\n"
      "  outages:\n"
      "    - {start_s: 10, duration_s: 2}\n"
      "    - {start_s: 20, duration_s: 1, period_s: 30}\n"
      "downlink:\n"
      "  delay_s: 0\n";
  const LinkProfile p = parse_profile(config::load_string(text, "full.yaml").root());
  EXPECT_EQ(p.name, "full");
  EXPECT_EQ(p.description, "all fields");
  const DirectionSpec& u = p.uplink;
  EXPECT_EQ(u.delay_s, 1.5);
  EXPECT_EQ(u.jitter.distribution, JitterSpec::Distribution::kNormal);
  EXPECT_EQ(u.jitter.scale_s, 0.2);
  EXPECT_TRUE(u.jitter.allow_reorder);
  EXPECT_EQ(u.bandwidth_bps, 9600);
  EXPECT_EQ(u.framing_overhead_bytes, 12u);
  EXPECT_EQ(u.queue.limit_bytes, 4096u);
  EXPECT_EQ(u.queue.limit_messages, 8u);
  EXPECT_EQ(u.queue.policy, QueueSpec::DropPolicy::kDropOldest);
  EXPECT_EQ(u.loss.probability, 0.02);
  ASSERT_TRUE(u.loss.burst.has_value());
  EXPECT_EQ(u.loss.burst->p_good_to_bad, 0.1);
  EXPECT_EQ(u.loss.burst->p_bad_to_good, 0.4);
  EXPECT_EQ(u.loss.burst->loss_in_good, 0.01);
  EXPECT_EQ(u.loss.burst->loss_in_bad, 0.9);
  EXPECT_EQ(u.duplicate_probability, 0.03);
  ASSERT_EQ(u.outages.size(), 2u);
  EXPECT_EQ(u.outages[0].start_s, 10);
  EXPECT_EQ(u.outages[0].duration_s, 2);
  EXPECT_EQ(u.outages[0].period_s, 0);
  EXPECT_EQ(u.outages[1].period_s, 30);

  // Defaults of everything optional.
  const DirectionSpec& d = p.downlink;
  EXPECT_EQ(d.delay_s, 0);
  EXPECT_EQ(d.jitter.distribution, JitterSpec::Distribution::kNone);
  EXPECT_FALSE(d.jitter.allow_reorder);
  EXPECT_EQ(d.bandwidth_bps, 0);
  EXPECT_EQ(d.framing_overhead_bytes, 0u);
  EXPECT_EQ(d.queue.limit_bytes, 0u);
  EXPECT_EQ(d.queue.limit_messages, 0u);
  EXPECT_EQ(d.queue.policy, QueueSpec::DropPolicy::kDropNewest);
  EXPECT_EQ(d.loss.probability, 0);
  EXPECT_FALSE(d.loss.burst.has_value());
  EXPECT_EQ(d.duplicate_probability, 0);
  EXPECT_TRUE(d.outages.empty());
}

TEST(LinkProfile, MinimalProfileParses) {
  const LinkProfile p = parse_profile(config::load_string(kMinimal, "min.yaml").root());
  EXPECT_EQ(p.uplink.delay_s, 1);
  EXPECT_EQ(p.downlink.delay_s, 2);
  EXPECT_EQ(p.description, "");
}

TEST(LinkProfile, NegativeDelayNamesFileLineAndField) {
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: -0.5\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:3:12: uplink.delay_s: expected a value >= 0, found -0.500000");
}

TEST(LinkProfile, NegativeBandwidthIsRejected) {
  EXPECT_EQ(parse_error("name: x\nuplink: {delay_s: 1}\ndownlink:\n  delay_s: 1\n"
                        "  bandwidth_bps: -9600\n"),
            "bad.yaml:5:18: downlink.bandwidth_bps: expected a value >= 0, found -9600.000000");
}

TEST(LinkProfile, UnknownKeysAreRejectedAtEveryLevel) {
  EXPECT_EQ(parse_error("name: x\nuplink: {delay_s: 1}\ndownlink: {delay_s: 1}\nlatency: 3\n"),
            "bad.yaml:4:1: latency: unknown key 'latency' (expected one of: name, description, "
            "uplink, downlink)");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  jitter_s: 0.1\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:4:3: uplink.jitter_s: unknown key 'jitter_s' (expected one of: delay_s, "
            "jitter, bandwidth_bps, framing_overhead_bytes, queue, loss, duplicate_probability, "
            "outages)");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  jitter: {distribution: uniform, "
                        "scale_s: 1, reorder: true}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:4:47: uplink.jitter.reorder: unknown key 'reorder' (expected one of: "
            "distribution, scale_s, allow_reorder)");
  EXPECT_EQ(parse_error("name: x\nuplink: {delay_s: 1}\ndownlink:\n  delay_s: 1\n  loss:\n"
                        "    burst: {p_good_to_bad: 0.1, p_bad_to_good: 0.5, loss_in_good: 0, "
                        "loss_in_bad: 1, start: good}\n"),
            "bad.yaml:6:86: downlink.loss.burst.start: unknown key 'start' (expected one of: "
            "p_good_to_bad, p_bad_to_good, loss_in_good, loss_in_bad)");
  EXPECT_EQ(parse_error("name: x\nuplink: {delay_s: 1}\ndownlink:\n  delay_s: 1\n  outages:\n"
                        "    - {start_s: 1, duration_s: 2, every_s: 3}\n"),
            "bad.yaml:6:35: downlink.outages[0].every_s: unknown key 'every_s' (expected one of: "
            "start_s, duration_s, period_s)");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  queue: {limit: 3}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:4:11: uplink.queue.limit: unknown key 'limit' (expected one of: limit_bytes, "
            "limit_messages, policy)");
}

TEST(LinkProfile, MissingRequiredFieldsAreNamed) {
  EXPECT_EQ(parse_error("name: x\nuplink:\n  bandwidth_bps: 1200\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:3:3: uplink.delay_s: missing field");
  EXPECT_EQ(parse_error("name: x\nuplink: {delay_s: 1}\n"),
            "bad.yaml:1:1: downlink: missing field");
  EXPECT_EQ(parse_error("uplink: {delay_s: 1}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:1:1: name: missing field");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  jitter: {scale_s: 0.1}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:11: uplink.jitter.distribution: missing field");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  jitter: {distribution: normal}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:11: uplink.jitter.scale_s: missing field");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  loss:\n    burst: {p_good_to_bad: 0.1}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:5:12: uplink.loss.burst.p_bad_to_good: missing field");
}

TEST(LinkProfile, WrongTypesAreNamedWithTheValueFound) {
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: soon\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:3:12: uplink.delay_s: expected a number, found 'soon'");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  framing_overhead_bytes: 1.5\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:27: uplink.framing_overhead_bytes: expected an integer, found '1.5'");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  jitter: {distribution: none, "
                        "allow_reorder: maybe}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:4:47: uplink.jitter.allow_reorder: expected true or false, found 'maybe'");
  EXPECT_EQ(parse_error("name: x\nuplink: 1.5\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:2:9: uplink: expected a map, found '1.5'");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  outages: {start_s: 1}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:12: uplink.outages: expected a list of outages");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  queue: {limit_messages: -3}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:27: uplink.queue.limit_messages: expected a non-negative integer, found -3");
}

TEST(LinkProfile, OutOfRangeValuesAreRejected) {
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  loss: {probability: 1.5}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:23: uplink.loss.probability: expected a probability in [0, 1], found "
            "1.500000");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  duplicate_probability: -0.1\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:26: uplink.duplicate_probability: expected a probability in [0, 1], found "
            "-0.100000");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  loss:\n    burst: {p_good_to_bad: 2, "
                        "p_bad_to_good: 0.5, loss_in_good: 0, loss_in_bad: 1}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:5:28: uplink.loss.burst.p_good_to_bad: expected a probability in [0, 1], "
            "found 2");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  jitter: {distribution: gamma, "
                        "scale_s: 1}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:4:26: uplink.jitter.distribution: unknown distribution 'gamma' (expected "
            "one of: none, uniform, normal, exponential)");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  queue: {policy: drop_random}\n"
                        "downlink: {delay_s: 1}\n"),
            "bad.yaml:4:19: uplink.queue.policy: unknown policy 'drop_random' (expected one of: "
            "drop_newest, drop_oldest)");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  outages:\n    - {start_s: 0, "
                        "duration_s: 5, period_s: 5}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:5:45: uplink.outages[0].period_s: expected period_s > duration_s (5), "
            "found 5");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  outages:\n    - {start_s: -1, "
                        "duration_s: 5}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:5:17: uplink.outages[0].start_s: expected a value >= 0, found -1.000000");
  EXPECT_EQ(parse_error("name: x\nuplink:\n  delay_s: 1\n  jitter: {distribution: none, "
                        "scale_s: 0.5}\ndownlink: {delay_s: 1}\n"),
            "bad.yaml:4:41: uplink.jitter.scale_s: scale_s must be 0 when distribution is none");
}

TEST(LinkProfile, LoadProfileNamesTheFileOnDisk) {
  const fs::path dir = fs::path(TELEPROG_BINARY_DIR) / "test_link_profiles";
  fs::create_directories(dir);
  const fs::path file = dir / "negative.yaml";
  {
    std::ofstream out(file);
    out << "# comment\nname: negative\nuplink:\n  delay_s: -1\ndownlink: {delay_s: 1}\n";
  }
  EXPECT_EQ(error_of([&] { load_profile(file.string()); }),
            file.string() + ":4:12: uplink.delay_s: expected a value >= 0, found -1.000000");
  EXPECT_EQ(error_of([&] { load_profile((dir / "absent.yaml").string()); }),
            (dir / "absent.yaml").string() + ": cannot open file");
}

}  // namespace
}  // namespace teleprog::link
