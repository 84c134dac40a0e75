#include "link_emulator/link/channel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace teleprog::link {
namespace {

using Event = LinkChannel::Event;

// Runs the channel to completion and returns every event (an executor jumping idle time; a
// pending event may already be due, so never poll before the channel's current time).
std::vector<Event> drain(LinkChannel& channel) {
  std::vector<Event> all;
  while (const auto next = channel.next_event_time()) {
    const auto events = channel.poll(std::max(*next, channel.now_s()));
    all.insert(all.end(), events.begin(), events.end());
  }
  return all;
}

// Five standard deviations of a binomial count: a correct model fails this with probability
// below 1e-6 per check; a wrong rate by a few sigma is caught.
double five_sigma(double n, double p) { return 5.0 * std::sqrt(n * p * (1 - p)); }

TEST(LinkChannel, DeliversExactlyOneDelayLaterWithUnlimitedBandwidth) {
  DirectionSpec spec;
  spec.delay_s = 1.28;
  LinkChannel channel(spec, 1);
  channel.submit(7, 500, 3.5);
  EXPECT_TRUE(channel.poll(std::nextafter(3.5 + 1.28, 0.0)).empty());
  const auto events = channel.poll(3.5 + 1.28);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].id, 7u);
  EXPECT_TRUE(events[0].delivered);
  EXPECT_EQ(events[0].reason, DropReason::kNone);
  EXPECT_EQ(events[0].time_s, 3.5 + 1.28);  // exact: no serialisation, no jitter
  EXPECT_EQ(events[0].submit_s, 3.5);
  EXPECT_DOUBLE_EQ(channel.counters().latency_sum_s, 1.28);
}

TEST(LinkChannel, SerialisationTimeIsWireBitsOverRate) {
  DirectionSpec spec;
  spec.bandwidth_bps = 1200;
  spec.framing_overhead_bytes = 16;
  spec.delay_s = 2.0;
  LinkChannel channel(spec, 1);
  // 134 + 16 = 150 bytes = 1200 bits = exactly 1 s at 1200 bit/s.
  EXPECT_EQ(channel.serialisation_time_s(134), 1.0);
  EXPECT_DOUBLE_EQ(channel.serialisation_time_s(59), 8.0 * 75 / 1200);
  channel.submit(1, 134, 0.0);
  channel.submit(2, 134, 0.0);   // waits for the first: tx 1..2 s
  channel.submit(3, 59, 10.0);   // idle transmitter: starts at once
  const auto events = drain(channel);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].time_s, 1.0 + 2.0);
  EXPECT_EQ(events[1].time_s, 2.0 + 2.0);
  EXPECT_DOUBLE_EQ(events[2].time_s, 10.0 + 8.0 * 75 / 1200 + 2.0);
}

TEST(LinkChannel, BackToBackMessagesLeaveAtTheConfiguredRate) {
  DirectionSpec spec;
  spec.bandwidth_bps = 1.0e6;
  spec.delay_s = 0.5;
  LinkChannel channel(spec, 1);
  const std::size_t payload = 1250;  // 10 000 bits = 10 ms each
  for (std::uint64_t id = 0; id < 100; ++id) channel.submit(id, payload, 0.0);
  const auto events = drain(channel);
  ASSERT_EQ(events.size(), 100u);
  for (std::size_t k = 0; k < events.size(); ++k) {
    EXPECT_EQ(events[k].id, k);
    // Accumulated sum of 10 ms steps: 1e-12 s covers the rounding of 100 additions.
    EXPECT_NEAR(events[k].time_s, 0.01 * static_cast<double>(k + 1) + 0.5, 1e-12);
  }
}

TEST(LinkChannel, QueueOverflowDropsTheNewestAndCountsThem) {
  DirectionSpec spec;
  spec.bandwidth_bps = 8000;  // 1000 bytes/s
  spec.queue.limit_messages = 3;
  LinkChannel channel(spec, 1);
  for (std::uint64_t id = 1; id <= 10; ++id) channel.submit(id, 100, 0.0);
  EXPECT_EQ(channel.queued_messages(), 3u);  // one on the wire, two waiting
  const auto events = drain(channel);
  std::vector<std::uint64_t> delivered, dropped;
  for (const Event& e : events) {
    (e.delivered ? delivered : dropped).push_back(e.id);
    if (!e.delivered) {
      EXPECT_EQ(e.reason, DropReason::kQueueFull);
      EXPECT_EQ(e.time_s, 0.0);
    }
  }
  EXPECT_EQ(delivered, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(dropped, (std::vector<std::uint64_t>{4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(channel.counters().dropped_queue, 7u);
  EXPECT_EQ(channel.counters().delivered, 3u);
  EXPECT_EQ(channel.counters().offered, 10u);
  // Space frees as transmissions end: once the three have left (0.3 s) new messages fit again.
  channel.submit(11, 100, 0.35);
  EXPECT_EQ(channel.queued_messages(), 1u);
  EXPECT_EQ(channel.poll(0.45).size(), 1u);
}

TEST(LinkChannel, QueueByteLimitCountsWireBytesIncludingFraming) {
  DirectionSpec spec;
  spec.bandwidth_bps = 8000;
  spec.framing_overhead_bytes = 20;
  spec.queue.limit_bytes = 360;  // three messages of 100 + 20
  LinkChannel channel(spec, 1);
  for (std::uint64_t id = 1; id <= 4; ++id) channel.submit(id, 100, 0.0);
  EXPECT_EQ(channel.queued_bytes(), 360u);
  channel.submit(5, 1, 0.0);  // 21 more bytes do not fit either
  drain(channel);
  EXPECT_EQ(channel.counters().dropped_queue, 2u);
  EXPECT_EQ(channel.counters().delivered, 3u);
}

TEST(LinkChannel, DropOldestDiscardsTheOldestWaitingNeverTheOneOnTheWire) {
  DirectionSpec spec;
  spec.bandwidth_bps = 8000;  // 100 bytes = 0.1 s
  spec.queue.limit_messages = 3;
  spec.queue.policy = QueueSpec::DropPolicy::kDropOldest;
  LinkChannel channel(spec, 1);
  for (std::uint64_t id = 1; id <= 5; ++id) channel.submit(id, 100, 0.0);
  const auto events = drain(channel);
  std::vector<std::uint64_t> delivered, dropped;
  for (const Event& e : events) (e.delivered ? delivered : dropped).push_back(e.id);
  EXPECT_EQ(delivered, (std::vector<std::uint64_t>{1, 4, 5}));
  EXPECT_EQ(dropped, (std::vector<std::uint64_t>{2, 3}));
  // The survivors move up: 4 follows 1 directly on the wire.
  ASSERT_EQ(events.size(), 5u);
  std::map<std::uint64_t, double> arrival;
  for (const Event& e : events) arrival[e.id] = e.time_s;
  EXPECT_DOUBLE_EQ(arrival[1], 0.1);
  EXPECT_DOUBLE_EQ(arrival[4], 0.2);
  EXPECT_DOUBLE_EQ(arrival[5], 0.3);
}

TEST(LinkChannel, DropOldestWithOnlyTheTransmittingMessageDropsTheNewOne) {
  DirectionSpec spec;
  spec.bandwidth_bps = 8000;
  spec.queue.limit_messages = 1;
  spec.queue.policy = QueueSpec::DropPolicy::kDropOldest;
  LinkChannel channel(spec, 1);
  channel.submit(1, 100, 0.0);
  channel.submit(2, 100, 0.05);
  const auto events = drain(channel);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].id, 2u);
  EXPECT_EQ(events[0].reason, DropReason::kQueueFull);
  EXPECT_EQ(events[1].id, 1u);
  EXPECT_TRUE(events[1].delivered);
}

TEST(LinkChannel, SeededIndependentLossRateIsWithinFiveSigmaOfTheConfiguredRate) {
  for (const double p : {0.01, 0.1, 0.5}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      DirectionSpec spec;
      spec.delay_s = 0.1;
      spec.loss.probability = p;
      LinkChannel channel(spec, seed);
      const int n = 100000;
      for (int i = 0; i < n; ++i) channel.submit(i, 100, i * 0.001);
      drain(channel);
      const auto& c = channel.counters();
      EXPECT_EQ(c.dropped_loss + c.delivered, static_cast<std::uint64_t>(n));
      EXPECT_NEAR(static_cast<double>(c.dropped_loss), n * p, five_sigma(n, p))
          << "p " << p << " seed " << seed;
    }
  }
}

TEST(LinkChannel, GilbertElliottLossMatchesItsStationaryRateAndComesInBursts) {
  DirectionSpec spec;
  spec.delay_s = 0.1;
  GilbertElliott ge{0.02, 0.2, 0.0, 1.0};
  spec.loss.burst = ge;
  const double pi_bad = ge.p_good_to_bad / (ge.p_good_to_bad + ge.p_bad_to_good);
  EXPECT_DOUBLE_EQ(stationary_loss_rate(spec.loss), pi_bad);
  LinkChannel channel(spec, 42);
  const int n = 200000;
  for (int i = 0; i < n; ++i) channel.submit(i, 100, i * 0.001);
  const auto events = drain(channel);
  ASSERT_EQ(events.size(), static_cast<std::size_t>(n));
  // Loss indicators form the chain's state sequence, which is correlated: the variance of the
  // mean is the binomial one times (1 + lambda) / (1 - lambda), lambda = 1 - p_gb - p_bg.
  const double lambda = 1 - ge.p_good_to_bad - ge.p_bad_to_good;
  const double bound = five_sigma(n, pi_bad) * std::sqrt((1 + lambda) / (1 - lambda));
  EXPECT_NEAR(static_cast<double>(channel.counters().dropped_loss), n * pi_bad, bound);

  // Runs of consecutive losses (in submission order; losses are reported at the end of
  // transmission, deliveries a delay later) are bad-state sojourns: geometric, mean 1 / p_bg = 5.
  std::vector<bool> lost(n, false);
  for (const Event& e : events) lost[e.id] = !e.delivered;
  std::vector<int> runs;
  int run = 0;
  for (const bool l : lost) {
    if (l) {
      ++run;
    } else if (run > 0) {
      runs.push_back(run);
      run = 0;
    }
  }
  ASSERT_GT(runs.size(), 1000u);
  double mean = 0;
  for (const int r : runs) mean += r;
  mean /= static_cast<double>(runs.size());
  const double p = ge.p_bad_to_good;
  const double se = std::sqrt(1 - p) / p / std::sqrt(static_cast<double>(runs.size()));
  EXPECT_NEAR(mean, 1 / p, 5 * se);
  // Independent loss at the same rate would give runs of mean 1 / (1 - rate) ~ 1.1.
  EXPECT_GT(mean, 3 * (1 / (1 - pi_bad)));
}

TEST(LinkChannel, IndependentAndBurstLossCombine) {
  DirectionSpec spec;
  spec.loss.probability = 0.05;
  spec.loss.burst = GilbertElliott{0.01, 0.25, 0.0, 0.5};
  const double rate = stationary_loss_rate(spec.loss);
  EXPECT_NEAR(rate, 1 - 0.95 * (1 - 0.5 * 0.01 / 0.26), 1e-15);
  LinkChannel channel(spec, 5);
  const int n = 200000;
  for (int i = 0; i < n; ++i) channel.submit(i, 10, i * 0.001);
  drain(channel);
  const double lambda = 1 - 0.01 - 0.25;
  const double bound = five_sigma(n, rate) * std::sqrt((1 + lambda) / (1 - lambda));
  EXPECT_NEAR(static_cast<double>(channel.counters().dropped_loss), n * rate, bound);
}

TEST(LinkChannel, NothingIsDeliveredInsideAnOutage) {
  DirectionSpec spec;
  spec.delay_s = 1.0;
  spec.outages.push_back({5.0, 3.0, 0.0});  // down during [5, 8)
  LinkChannel channel(spec, 1);
  std::map<std::uint64_t, double> submitted;
  for (std::uint64_t k = 0; k <= 120; ++k) {
    const double t = 0.125 * static_cast<double>(k);  // exact binary steps up to 15 s
    channel.submit(k, 50, t);
    submitted[k] = t;
  }
  const auto events = drain(channel);
  ASSERT_EQ(events.size(), submitted.size());
  for (const Event& e : events) {
    const double t = submitted[e.id];
    if (e.delivered) {
      EXPECT_FALSE(e.time_s >= 5.0 && e.time_s < 8.0) << e.time_s;
      EXPECT_EQ(e.time_s, t + 1.0);
    }
    // Sent inside the window (dropped at tx start) or arriving inside it (dropped on arrival).
    const bool expect_drop = (t >= 5.0 && t < 8.0) || (t + 1.0 >= 5.0 && t + 1.0 < 8.0);
    EXPECT_EQ(e.delivered, !expect_drop) << "sent at " << t;
    if (!e.delivered) {
      EXPECT_EQ(e.reason, DropReason::kOutage);
      EXPECT_EQ(e.time_s, t >= 5.0 ? t : t + 1.0);
    }
  }
  // Sent in [4, 8): 32 messages at 8 per second.
  EXPECT_EQ(channel.counters().dropped_outage, 32u);
}

TEST(LinkChannel, PeriodicOutagesRepeatEveryPeriod) {
  const std::vector<Outage> outages{{2.0, 1.0, 5.0}};
  EXPECT_FALSE(in_outage(outages, 1.999));
  EXPECT_TRUE(in_outage(outages, 2.0));
  EXPECT_TRUE(in_outage(outages, 2.999));
  EXPECT_FALSE(in_outage(outages, 3.0));  // half-open: the link is back at the end instant
  EXPECT_TRUE(in_outage(outages, 7.5));
  EXPECT_TRUE(in_outage(outages, 12.0));
  EXPECT_FALSE(in_outage(outages, 13.5));

  DirectionSpec spec;
  spec.outages = outages;
  spec.jitter = {JitterSpec::Distribution::kUniform, 0.3, true};
  LinkChannel channel(spec, 9);
  for (int k = 0; k < 2000; ++k) channel.submit(k, 10, 0.01 * k);
  for (const Event& e : drain(channel)) {
    if (e.delivered) {
      EXPECT_FALSE(in_outage(outages, e.time_s)) << e.time_s;
    }
  }
  EXPECT_GT(channel.counters().dropped_outage, 0u);
}

TEST(LinkChannel, OutageDiscardsQueuedMessagesWithoutUsingTheTransmitter) {
  DirectionSpec spec;
  spec.bandwidth_bps = 800;  // 10 bytes = 0.1 s
  spec.outages.push_back({0.05, 0.2, 0.0});
  LinkChannel channel(spec, 1);
  channel.submit(1, 10, 0.0);   // on the wire 0..0.1 s, arrives 0.1 s inside the outage
  channel.submit(2, 10, 0.0);   // would start at 0.1 s, inside the outage
  channel.submit(3, 10, 0.3);   // link is back
  const auto events = drain(channel);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].id, 1u);
  EXPECT_EQ(events[0].reason, DropReason::kOutage);
  EXPECT_EQ(events[1].id, 2u);
  EXPECT_EQ(events[1].reason, DropReason::kOutage);
  EXPECT_DOUBLE_EQ(events[1].time_s, 0.1);
  EXPECT_TRUE(events[2].delivered);
  EXPECT_DOUBLE_EQ(events[2].time_s, 0.4);
}

TEST(LinkChannel, JitterWithoutReorderingKeepsTheSubmissionOrder) {
  DirectionSpec spec;
  spec.delay_s = 1.0;
  spec.jitter = {JitterSpec::Distribution::kExponential, 0.5, false};
  LinkChannel channel(spec, 3);
  for (int k = 0; k < 5000; ++k) channel.submit(k, 10, 0.01 * k);
  const auto events = drain(channel);
  ASSERT_EQ(events.size(), 5000u);
  for (std::size_t k = 0; k < events.size(); ++k) {
    EXPECT_EQ(events[k].id, k);
    if (k > 0) {
      EXPECT_GE(events[k].time_s, events[k - 1].time_s);
    }
    EXPECT_GE(events[k].time_s, events[k].submit_s + 1.0);
  }
}

TEST(LinkChannel, JitterWithReorderingAllowedDoesReorder) {
  DirectionSpec spec;
  spec.delay_s = 1.0;
  spec.jitter = {JitterSpec::Distribution::kExponential, 0.5, true};
  LinkChannel channel(spec, 3);
  for (int k = 0; k < 5000; ++k) channel.submit(k, 10, 0.01 * k);
  const auto events = drain(channel);
  int inversions = 0;
  for (std::size_t k = 1; k < events.size(); ++k) {
    if (events[k].id < events[k - 1].id) ++inversions;
    EXPECT_GE(events[k].time_s, events[k - 1].time_s);  // poll still returns time order
  }
  EXPECT_GT(inversions, 100);
}

TEST(LinkChannel, JitterDistributionsHaveTheirDocumentedMeanAndSupport) {
  struct Case {
    JitterSpec::Distribution distribution;
    double expected_mean_over_scale;
  };
  const double kPi = 3.14159265358979323846;
  for (const Case c : {Case{JitterSpec::Distribution::kUniform, 0.5},
                       Case{JitterSpec::Distribution::kNormal, std::sqrt(2 / kPi)},
                       Case{JitterSpec::Distribution::kExponential, 1.0}}) {
    DirectionSpec spec;
    spec.delay_s = 2.0;
    spec.jitter = {c.distribution, 0.2, true};
    LinkChannel channel(spec, 11);
    const int n = 50000;
    for (int k = 0; k < n; ++k) channel.submit(k, 10, 1.0 * k);  // far apart: no interaction
    double sum = 0, sum2 = 0;
    for (const Event& e : drain(channel)) {
      const double j = e.time_s - e.submit_s - 2.0;
      ASSERT_GE(j, -1e-9);
      if (c.distribution == JitterSpec::Distribution::kUniform) {
        ASSERT_LE(j, 0.2 + 1e-9);
      }
      sum += j;
      sum2 += j * j;
    }
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    // Five standard errors of the sample mean.
    EXPECT_NEAR(mean, c.expected_mean_over_scale * 0.2, 5 * sd / std::sqrt(n));
  }
}

TEST(LinkChannel, DuplicatesArriveAfterTheirOriginalWithoutUsingBandwidth) {
  DirectionSpec spec;
  spec.delay_s = 0.5;
  spec.bandwidth_bps = 8000;  // 100 bytes = 0.1 s
  spec.duplicate_probability = 0.3;
  LinkChannel channel(spec, 17);
  const int n = 20000;
  for (int k = 0; k < n; ++k) channel.submit(k, 100, 0.0);  // back to back
  const auto events = drain(channel);
  std::map<std::uint64_t, int> originals_seen, copies_seen;
  std::map<std::uint64_t, double> original_time;
  for (const Event& e : events) {
    ASSERT_TRUE(e.delivered);
    if (e.duplicate) {
      ++copies_seen[e.id];
      ASSERT_EQ(originals_seen[e.id], 1) << "copy before its original";
      EXPECT_EQ(e.time_s, original_time[e.id]);  // no jitter: same instant
      EXPECT_TRUE(e.last_for_id);
    } else {
      ++originals_seen[e.id];
      original_time[e.id] = e.time_s;
      // Copies take no transmitter time: message k still leaves at (k + 1) * 0.1 s.
      EXPECT_NEAR(e.time_s, 0.1 * static_cast<double>(e.id + 1) + 0.5, 1e-9);
    }
  }
  EXPECT_EQ(originals_seen.size(), static_cast<std::size_t>(n));
  for (const auto& [id, count] : copies_seen) EXPECT_EQ(count, 1) << id;
  EXPECT_EQ(channel.counters().duplicated, copies_seen.size());
  EXPECT_NEAR(static_cast<double>(copies_seen.size()), n * 0.3, five_sigma(n, 0.3));
}

TEST(LinkChannel, LastForIdMarksTheFinalEventOfEachMessage) {
  DirectionSpec spec;
  spec.delay_s = 0.5;
  spec.jitter = {JitterSpec::Distribution::kUniform, 1.0, true};
  spec.duplicate_probability = 0.5;
  spec.loss.probability = 0.2;
  LinkChannel channel(spec, 23);
  for (int k = 0; k < 3000; ++k) channel.submit(k, 10, 0.01 * k);
  std::set<std::uint64_t> finished;
  for (const Event& e : drain(channel)) {
    ASSERT_EQ(finished.count(e.id), 0u) << "event after the last one for id " << e.id;
    if (e.last_for_id) finished.insert(e.id);
  }
  EXPECT_EQ(finished.size(), 3000u);
}

TEST(LinkChannel, SameSeedGivesTheSameEventsWhateverThePollCadence) {
  DirectionSpec spec;
  spec.delay_s = 0.3;
  spec.bandwidth_bps = 9600;
  spec.jitter = {JitterSpec::Distribution::kNormal, 0.05, true};
  spec.loss.probability = 0.1;
  spec.loss.burst = GilbertElliott{0.05, 0.3, 0.0, 0.8};
  spec.duplicate_probability = 0.1;
  spec.queue.limit_messages = 5;
  spec.queue.policy = QueueSpec::DropPolicy::kDropOldest;
  spec.outages.push_back({3.0, 0.5, 4.0});
  const auto run = [&](std::uint64_t seed, double poll_step_s) {
    LinkChannel channel(spec, seed);
    std::vector<Event> all;
    double t = 0;
    for (int k = 0; k < 2000; ++k) {
      const double submit_s = 0.013 * k;
      while (t + poll_step_s <= submit_s) {
        t += poll_step_s;
        const auto events = channel.poll(t);
        all.insert(all.end(), events.begin(), events.end());
      }
      channel.submit(k, 20 + k % 50, submit_s);
    }
    const auto rest = drain(channel);
    all.insert(all.end(), rest.begin(), rest.end());
    return all;
  };
  const auto a = run(99, 0.001);
  const auto b = run(99, 0.5);
  const auto c = run(100, 0.001);
  ASSERT_EQ(a.size(), b.size());
  bool differs_from_other_seed = a.size() != c.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].time_s, b[i].time_s);
    EXPECT_EQ(a[i].reason, b[i].reason);
    EXPECT_EQ(a[i].duplicate, b[i].duplicate);
    if (i < c.size() && (a[i].id != c[i].id || a[i].time_s != c[i].time_s)) {
      differs_from_other_seed = true;
    }
  }
  EXPECT_TRUE(differs_from_other_seed);
}

TEST(LinkChannel, NextEventTimeLetsAnExecutorJumpIdleTime) {
  DirectionSpec spec;
  spec.delay_s = 10.0;
  spec.bandwidth_bps = 800;  // 10 bytes = 0.1 s
  LinkChannel channel(spec, 1);
  EXPECT_FALSE(channel.next_event_time().has_value());
  channel.submit(1, 10, 0.0);
  channel.submit(2, 10, 0.0);
  // The first arrival is pending; the transmitter frees at 0.1 s with the second waiting.
  ASSERT_TRUE(channel.next_event_time().has_value());
  EXPECT_DOUBLE_EQ(*channel.next_event_time(), 0.1);
  EXPECT_TRUE(channel.poll(0.1).empty());
  EXPECT_DOUBLE_EQ(*channel.next_event_time(), 10.1);
  EXPECT_EQ(channel.poll(10.1).size(), 1u);
  EXPECT_DOUBLE_EQ(*channel.next_event_time(), 10.2);
  EXPECT_EQ(channel.poll(10.2).size(), 1u);
  EXPECT_FALSE(channel.next_event_time().has_value());
}

TEST(LinkChannel, TimeGoingBackwardsIsRefused) {
  LinkChannel channel(DirectionSpec{}, 1);
  channel.poll(5.0);
  EXPECT_THROW(channel.submit(1, 10, 4.0), std::invalid_argument);
  EXPECT_THROW(channel.poll(4.9), std::invalid_argument);
  EXPECT_THROW(channel.poll(std::nan("")), std::invalid_argument);
}

TEST(LinkChannel, InvalidSpecsAreRefusedWithTheField) {
  DirectionSpec spec;
  spec.delay_s = -1;
  try {
    LinkChannel channel(spec, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "link direction spec: delay_s: expected a finite value >= 0, found -1");
  }
  spec = {};
  spec.loss.probability = 1.5;
  EXPECT_THROW(LinkChannel(spec, 1), std::invalid_argument);
  spec = {};
  spec.outages.push_back({0, 2, 1});
  EXPECT_THROW(LinkChannel(spec, 1), std::invalid_argument);
}

TEST(Link, DirectionsUseIndependentSeedsDerivedFromTheRunSeed) {
  EXPECT_NE(channel_seed(7, transport::Direction::kUplink),
            channel_seed(7, transport::Direction::kDownlink));
  EXPECT_NE(channel_seed(7, transport::Direction::kUplink),
            channel_seed(8, transport::Direction::kUplink));
  EXPECT_THROW(channel_seed(7, transport::Direction::kLocal), std::invalid_argument);

  LinkProfile profile;
  profile.name = "p";
  profile.uplink.loss.probability = 0.5;
  profile.downlink.loss.probability = 0.5;
  Link link(profile, 7);
  LinkChannel reference(profile.uplink, channel_seed(7, transport::Direction::kUplink));
  for (int k = 0; k < 200; ++k) {
    link.uplink().submit(k, 10, 0.0);
    link.downlink().submit(k, 10, 0.0);
    reference.submit(k, 10, 0.0);
  }
  const auto up = link.uplink().poll(1.0);
  const auto down = link.downlink().poll(1.0);
  const auto ref = reference.poll(1.0);
  ASSERT_EQ(up.size(), ref.size());
  int same_fate = 0;
  for (std::size_t i = 0; i < up.size(); ++i) {
    EXPECT_EQ(up[i].id, ref[i].id);
    EXPECT_EQ(up[i].delivered, ref[i].delivered);
    same_fate += up[i].delivered == down[i].delivered ? 1 : 0;
  }
  EXPECT_LT(same_fate, 200);  // the downlink draws a different stream
  EXPECT_THROW(link.channel(transport::Direction::kLocal), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::link
