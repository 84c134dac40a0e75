#include "common/transport/reliable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

namespace teleprog::transport {
namespace {

CommandStream make_stream(std::uint64_t stream_id, std::uint64_t first_seq, int count) {
  CommandStream s;
  s.stream_id = stream_id;
  s.first_seq = first_seq;
  for (int i = 0; i < count; ++i) {
    WireCommand c;
    c.seq = first_seq + i;
    c.op = "Move";
    s.commands.push_back(c);
  }
  return s;
}

std::vector<std::uint64_t> seqs(const std::vector<CommandReceiver::Delivered>& d) {
  std::vector<std::uint64_t> out;
  for (const auto& x : d) out.push_back(x.command.seq);
  return out;
}

TEST(CommandReceiver, DeliversInOrderOnceDespiteReorderingAndDuplicates) {
  CommandReceiver rx;
  const auto s1 = make_stream(1, 1, 3);
  const auto s2 = make_stream(2, 4, 2);
  EXPECT_TRUE(rx.on_message(s2).empty());  // early: held back
  EXPECT_FALSE(rx.last_was_duplicate());
  EXPECT_EQ(rx.ack_seq(), 0u);
  const auto ready = rx.on_message(s1);
  ASSERT_EQ(ready.size(), 5u);
  for (std::size_t i = 0; i < ready.size(); ++i) EXPECT_EQ(ready[i].command.seq, i + 1);
  EXPECT_EQ(ready[3].stream_id, 2u);
  EXPECT_EQ(ready[3].index_in_stream, 0u);
  EXPECT_TRUE(rx.on_message(s1).empty());
  EXPECT_TRUE(rx.last_was_duplicate());
  EXPECT_EQ(rx.duplicates(), 3u);
  EXPECT_EQ(rx.ack_seq(), 5u);
}

TEST(CommandReceiver, WhileHeldKeepsEverythingAndAResyncDropsWhatLiesBelowItsPoint) {
  CommandReceiver rx;
  ASSERT_EQ(rx.on_message(make_stream(1, 1, 2)).size(), 2u);
  rx.hold(true);  // the workcell halted at seq 2
  EXPECT_TRUE(rx.on_message(make_stream(2, 3, 2)).empty()) << "sent before the station knew";
  EXPECT_TRUE(rx.on_message(make_stream(3, 6, 2)).empty()) << "sent after the resume, overtook it";
  EXPECT_EQ(rx.ack_seq(), 2u);
  EXPECT_EQ(rx.buffered(), 4u);
  // The resume: execution continues at 6; 3 and 4 were dropped by the station (5 never sent).
  EXPECT_EQ(seqs(rx.resync(6)), (std::vector<std::uint64_t>{3, 4}));
  EXPECT_TRUE(rx.take_ready().empty()) << "still held";
  rx.hold(false);
  EXPECT_EQ(seqs(rx.take_ready()), (std::vector<std::uint64_t>{6, 7}));
  EXPECT_EQ(rx.ack_seq(), 7u);
}

TEST(CommandSender, ATimeoutResendsOnlyTheOldestUntilTheFarSideAnswersThenWhatIsStillDue) {
  CommandSender tx(3.0);
  tx.on_sent(make_stream(1, 1, 2), 10, 0.0);
  tx.on_sent(make_stream(2, 3, 1), 10, 0.5);
  EXPECT_TRUE(tx.due_for_retransmission(2.9).empty());
  auto due = tx.due_for_retransmission(3.0);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].first_seq, 1u);
  EXPECT_TRUE(due[0].retransmission);
  EXPECT_TRUE(tx.due_for_retransmission(3.6).empty()) << "probing: the second waits for an answer";
  tx.on_ack(2, 4.0);  // the resent first message got through
  EXPECT_EQ(tx.unacknowledged_messages(), 1u);
  due = tx.due_for_retransmission(4.0);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].first_seq, 3u);
  tx.on_ack(3, 5.0);
  EXPECT_EQ(tx.unacknowledged_messages(), 0u);
  EXPECT_EQ(tx.next_seq(), 4u);
  EXPECT_EQ(tx.retransmissions(), 2u);
}

TEST(CommandSender, RejectsAGapInSequenceNumbers) {
  CommandSender tx(1.0);
  tx.on_sent(make_stream(1, 1, 2), 10, 0.0);
  EXPECT_THROW(tx.on_sent(make_stream(2, 5, 1), 10, 0.0), std::invalid_argument);
  EXPECT_THROW(CommandSender(0.0), std::invalid_argument);
}

SenderConfig slow_link(double bandwidth_bps, double initial_rto_s) {
  SenderConfig c;
  c.rtt.initial_rto_s = initial_rto_s;
  c.link = {bandwidth_bps, 0};
  return c;
}

TEST(CommandSender, TheTimeoutCountsFromWhenTheMessageLeavesTheTransmitterBehindWhatIsQueuedAhead) {
  // 80 bit/s: 100 bytes take 10 s to serialise.
  CommandSender tx(slow_link(80, 5.0));
  ASSERT_TRUE(tx.admits(100, 0.0));
  tx.on_sent(make_stream(1, 1, 1), 100, 0.0);
  EXPECT_DOUBLE_EQ(tx.transmitter_free_s(), 10.0);
  EXPECT_FALSE(tx.admits(100, 0.0)) << "the second would wait 10 s at the link";
  EXPECT_FALSE(tx.admits(100, 9.4));
  ASSERT_TRUE(tx.admits(100, 9.5)) << "within the 0.5 s backlog allowance";
  tx.on_sent(make_stream(2, 2, 1), 100, 9.5);
  EXPECT_DOUBLE_EQ(tx.transmitter_free_s(), 20.0);
  // The first counts from 10 s, the second from 20 s: 5 s each.
  EXPECT_TRUE(tx.due_for_retransmission(14.9).empty());
  tx.on_ack(1, 14.0);  // a round trip of 4 s after it left
  EXPECT_TRUE(tx.due_for_retransmission(24.9).empty()) << "timed from 20 s, not from 9.5 s";
  EXPECT_DOUBLE_EQ(tx.rtt().srtt_s(), 4.0);
}

TEST(CommandSender, KarnTakesRoundTripsOnlyFromMessagesSentOnceAndTheTimeoutFollowsThem) {
  CommandSender tx(7.12);
  EXPECT_DOUBLE_EQ(tx.rto_s(), 7.12);
  double t = 0;
  for (std::uint64_t seq = 1; seq <= 20; ++seq, t += 3.0) {
    tx.on_sent(make_stream(seq, seq, 1), 10, t);
    tx.on_ack(seq, t + 2.56);
  }
  EXPECT_EQ(tx.rtt().samples(), 20u);
  EXPECT_NEAR(tx.rtt().srtt_s(), 2.56, 1e-9);
  // No jitter: the deviation decays and the margin (max(0.25 s, 10 %)) is what remains.
  EXPECT_NEAR(tx.rto_s(), 2.56 + 0.256, 0.01);
  // A resent message's acknowledgement gives no sample, whichever copy it answers.
  tx.on_sent(make_stream(21, 21, 1), 10, t);
  ASSERT_EQ(tx.due_for_retransmission(t + 3.0).size(), 1u);
  tx.on_ack(21, t + 3.1);
  EXPECT_EQ(tx.rtt().samples(), 20u);
}

TEST(CommandSender, ProbesOfAnOutageBackOffExponentiallyAndTheBackOffEndsWhenTheLinkAnswers) {
  CommandSender tx(2.0);
  tx.on_sent(make_stream(1, 1, 1), 10, 0.0);
  std::vector<double> probes;
  for (double t = 0; t < 100; t += 0.01) {
    if (!tx.due_for_retransmission(t).empty()) probes.push_back(t);
  }
  // 2 s, then 4, 8, 16 and 32 s later (within the loop's 10 ms step).
  ASSERT_GE(probes.size(), 5u);
  EXPECT_NEAR(probes[0], 2.0, 0.011);
  for (std::size_t i = 1; i < 5; ++i) {
    EXPECT_NEAR(probes[i] - probes[i - 1], 2.0 * std::ldexp(1.0, static_cast<int>(i)), 0.011) << i;
  }
  EXPECT_GT(tx.rto_s(), 2.0);
  tx.on_ack(1, 100.0);
  EXPECT_DOUBLE_EQ(tx.rto_s(), 2.0) << "no sample (resent), but the back-off ended";
}

TEST(CommandSender, AMessageTheFarSideHoldsOutOfOrderIsNeverResent) {
  CommandSender tx(3.0);
  tx.on_sent(make_stream(1, 1, 2), 10, 0.0);  // lost
  tx.on_sent(make_stream(2, 3, 2), 10, 0.1);  // arrives early, held: "accepted 4"
  tx.on_received(4, 2.0);
  std::vector<std::uint64_t> resent;
  for (double t = 0; t < 30; t += 0.1) {
    for (const auto& m : tx.due_for_retransmission(t)) resent.push_back(m.first_seq);
    if (t > 8 && t < 8.15) tx.on_ack(4, t);  // the first one's copy filled the gap
  }
  EXPECT_EQ(resent, (std::vector<std::uint64_t>{1})) << "only what the far side did not have";
  EXPECT_EQ(tx.unacknowledged_messages(), 0u);
}

TEST(CommandSender, TheWindowKeepsTheUnacknowledgedBytesOnTheLinkWithinTheBandwidthDelayProduct) {
  // 1200 bit/s and a measured round trip of 2 s: 300 bytes may be on the link unacknowledged.
  CommandSender tx(slow_link(1200, 6.0));
  tx.on_sent(make_stream(1, 1, 1), 30, 0.0);
  tx.on_ack(1, 0.2 + 2.0);
  EXPECT_EQ(tx.window_bytes(), 300u);
  tx.on_sent(make_stream(2, 2, 1), 200, 10.0);  // leaves at 11.33 s
  tx.on_sent(make_stream(3, 3, 1), 200, 11.0);  // leaves at 12.67 s
  EXPECT_TRUE(tx.admits(200, 12.2)) << "200 bytes on the link: within the window";
  EXPECT_FALSE(tx.admits(200, 12.7)) << "400 bytes on the link, the transmitter idle";
  tx.on_ack(2, 13.4);
  EXPECT_TRUE(tx.admits(200, 13.4));
}

TEST(ReliableProtocol, EveryCommandArrivesExactlyOnceAndNoAcknowledgedMessageIsResentOverASeededLossyLink) {
  // 30 % loss each way, random extra delay with reordering: the protocol delivers 1..N in order,
  // and what the far side acknowledged (cumulatively or held out of order) never goes again.
  std::mt19937 rng(11);
  std::bernoulli_distribution lost(0.3);
  std::uniform_real_distribution<double> delay(0.5, 1.5);
  CommandSender tx(4.0);
  CommandReceiver rx;
  std::multimap<double, CommandStream> uplink;
  std::multimap<double, std::pair<std::uint64_t, std::uint64_t>> downlink;  // (ack, held last seq)
  std::vector<std::uint64_t> delivered;
  std::map<std::uint64_t, double> acknowledged_at;  // last seq -> when the sender learned it
  int resent_after_ack = 0;
  std::uint64_t seq = 1;
  for (double t = 0; t < 2000 && (seq <= 60 || tx.unacknowledged_messages() > 0); t += 0.05) {
    if (seq <= 60 && std::fmod(t, 1.0) < 0.05) {
      const auto s = make_stream(seq, seq, 3);
      seq += 3;
      tx.on_sent(s, 10, t);
      if (!lost(rng)) uplink.emplace(t + delay(rng), s);
    }
    for (const auto& s : tx.due_for_retransmission(t)) {
      if (acknowledged_at.count(s.commands.back().seq) != 0) ++resent_after_ack;
      if (!lost(rng)) uplink.emplace(t + delay(rng), s);
    }
    while (!uplink.empty() && uplink.begin()->first <= t) {
      const CommandStream s = uplink.begin()->second;
      uplink.erase(uplink.begin());
      for (const auto& d : rx.on_message(s)) delivered.push_back(d.command.seq);
      const std::uint64_t held = rx.ack_seq() < s.commands.back().seq ? s.commands.back().seq : 0;
      if (!lost(rng)) downlink.emplace(t + delay(rng), std::make_pair(rx.ack_seq(), held));
    }
    while (!downlink.empty() && downlink.begin()->first <= t) {
      const auto [ack, held] = downlink.begin()->second;
      downlink.erase(downlink.begin());
      for (std::uint64_t last = 3; last <= ack; last += 3) acknowledged_at.emplace(last, t);
      tx.on_ack(ack, t);
      if (held != 0) {
        acknowledged_at.emplace(held, t);
        tx.on_received(held, t);
      }
    }
  }
  ASSERT_EQ(delivered.size(), 60u);
  for (std::size_t i = 0; i < delivered.size(); ++i) EXPECT_EQ(delivered[i], i + 1);
  EXPECT_GT(tx.retransmissions(), 0u);
  EXPECT_EQ(resent_after_ack, 0);
}

TEST(JoinSeq, AJoiningStationNumbersFromTheNextMultipleOf2To32AboveTheWorkcellsAck) {
  EXPECT_EQ(join_seq(0), std::uint64_t{1} << 32);
  EXPECT_EQ(join_seq((std::uint64_t{1} << 32) - 1), std::uint64_t{1} << 32);
  EXPECT_EQ(join_seq(std::uint64_t{1} << 32), std::uint64_t{2} << 32);
  EXPECT_THROW(join_seq(~std::uint64_t{0}), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::transport
