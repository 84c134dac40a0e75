#include "common/transport/reliable.h"

#include <gtest/gtest.h>

#include <algorithm>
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

TEST(CommandReceiver, DeliversInOrderOnceDespiteReorderingAndDuplicates) {
  CommandReceiver rx;
  const auto s1 = make_stream(1, 1, 3);
  const auto s2 = make_stream(2, 4, 2);
  EXPECT_TRUE(rx.on_message(s2).empty());  // early: held back
  EXPECT_EQ(rx.ack_seq(), 0u);
  const auto ready = rx.on_message(s1);
  ASSERT_EQ(ready.size(), 5u);
  for (std::size_t i = 0; i < ready.size(); ++i) EXPECT_EQ(ready[i].command.seq, i + 1);
  EXPECT_EQ(ready[3].stream_id, 2u);
  EXPECT_EQ(ready[3].index_in_stream, 0u);
  EXPECT_TRUE(rx.on_message(s1).empty());
  EXPECT_EQ(rx.duplicates(), 3u);
  EXPECT_EQ(rx.ack_seq(), 5u);
}

TEST(CommandSender, RetransmitsAfterTimeoutUntilAcknowledged) {
  CommandSender tx(3.0);
  tx.on_sent(make_stream(1, 1, 2), 0.0);
  tx.on_sent(make_stream(2, 3, 1), 0.5);
  EXPECT_TRUE(tx.due_for_retransmission(2.9).empty());
  auto due = tx.due_for_retransmission(3.0);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_TRUE(due[0].retransmission);
  tx.on_ack(2);
  EXPECT_EQ(tx.unacknowledged_messages(), 1u);
  EXPECT_EQ(tx.due_for_retransmission(3.5).size(), 1u);
  tx.on_ack(3);
  EXPECT_EQ(tx.unacknowledged_messages(), 0u);
  EXPECT_EQ(tx.next_seq(), 4u);
}

TEST(CommandSender, RejectsAGapInSequenceNumbers) {
  CommandSender tx(1.0);
  tx.on_sent(make_stream(1, 1, 2), 0.0);
  EXPECT_THROW(tx.on_sent(make_stream(2, 5, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(CommandSender(0.0), std::invalid_argument);
}

TEST(ReliableProtocol, EveryCommandArrivesExactlyOnceOverASeededLossyLink) {
  // 30 % loss each way, random extra delay: the protocol still delivers 1..N in order.
  std::mt19937 rng(11);
  std::bernoulli_distribution lost(0.3);
  CommandSender tx(2.0);
  CommandReceiver rx;
  std::vector<std::uint64_t> delivered;
  std::uint64_t seq = 1;
  for (int stream = 1; stream <= 20; ++stream) {
    const auto s = make_stream(stream, seq, 3);
    seq += 3;
    tx.on_sent(s, stream);
    if (!lost(rng)) {
      for (const auto& d : rx.on_message(s)) delivered.push_back(d.command.seq);
      if (!lost(rng)) tx.on_ack(rx.ack_seq());
    }
  }
  for (double t = 21; tx.unacknowledged_messages() > 0 && t < 1000; t += 1.0) {
    for (const auto& s : tx.due_for_retransmission(t)) {
      if (lost(rng)) continue;
      for (const auto& d : rx.on_message(s)) delivered.push_back(d.command.seq);
      if (!lost(rng)) tx.on_ack(rx.ack_seq());
    }
  }
  ASSERT_EQ(delivered.size(), 60u);
  for (std::size_t i = 0; i < delivered.size(); ++i) EXPECT_EQ(delivered[i], i + 1);
  EXPECT_GT(tx.retransmissions(), 0u);
}

}  // namespace
}  // namespace teleprog::transport
