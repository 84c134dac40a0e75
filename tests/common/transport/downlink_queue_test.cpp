// The workcell's downlink queue: on a slow link what the station needs first goes first, states
// are thinned to their share of the link, waiting statuses of one command merge; on a fast link
// every message leaves at once, unchanged, in push order.
#include "common/transport/downlink_queue.h"

#include <gtest/gtest.h>

namespace teleprog::transport {
namespace {

CommandStatus status(std::uint64_t seq, CommandStatus::State state, std::uint64_t ack) {
  CommandStatus s;
  s.stream_id = 1;
  s.seq = seq;
  s.state = state;
  s.ack_seq = ack;
  s.reason = "a reason";
  s.wrench_E = {1, 2, 3, 4, 5, 6};
  return s;
}

WorkcellState state(std::uint64_t header_seq) {
  WorkcellState w;
  w.header.seq = header_seq;
  return w;
}

DownlinkQueueConfig slow() {
  DownlinkQueueConfig c;
  c.link = {80, 0};  // 10 bytes/s
  c.size = [](const Message&) { return std::size_t{10}; };  // 1 s each
  return c;
}

std::vector<Topic> topics(const std::vector<Message>& ms) {
  std::vector<Topic> out;
  for (const auto& m : ms) out.push_back(topic_of(m));
  return out;
}

TEST(DownlinkQueue, OnAFastLinkEveryMessageLeavesAtOnceUnchangedInPushOrder) {
  DownlinkQueue q({});  // unlimited
  q.push(state(1), 0.0);
  q.push(status(1, CommandStatus::State::kAccepted, 1), 0.0);
  q.push(status(1, CommandStatus::State::kStarted, 1), 0.0);
  const auto out = q.take(0.0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(topics(out), (std::vector<Topic>{Topic::kWorkcellState, Topic::kCommandStatus, Topic::kCommandStatus}));
  EXPECT_EQ(std::get<CommandStatus>(out[2]).reason, "a reason");
  EXPECT_EQ(q.stats().statuses_merged, 0u);
}

TEST(DownlinkQueue, OnASlowLinkStatusesAndAlertsGoBeforeEnvironmentUpdatesBeforeStates) {
  DownlinkQueue q(slow());
  q.push(status(1, CommandStatus::State::kAccepted, 1), 0.0);  // the link was free: it leaves
  q.push(state(1), 0.0);
  q.push(EnvironmentUpdate{}, 0.0);
  q.push(Alert{}, 0.0);
  std::vector<Topic> order;
  for (double t = 0; t < 20; t += 0.1) {
    for (const auto& m : q.take(t)) order.push_back(topic_of(m));
  }
  EXPECT_EQ(order, (std::vector<Topic>{Topic::kCommandStatus, Topic::kAlert, Topic::kEnvironmentUpdate,
                                       Topic::kWorkcellState}));
}

TEST(DownlinkQueue, AWaitingStatusIsReplacedInItsPlaceByTheSameCommandsNewerOneWithTheNewestAck) {
  DownlinkQueue q(slow());
  q.push(status(1, CommandStatus::State::kDone, 1), 0.0);  // leaves
  q.push(status(2, CommandStatus::State::kAccepted, 2), 0.0);
  q.push(status(3, CommandStatus::State::kAccepted, 3), 0.0);
  q.push(status(2, CommandStatus::State::kDone, 3), 0.5);
  std::vector<CommandStatus> out;
  for (double t = 0; t < 5; t += 0.1) {
    for (const auto& m : q.take(t)) out.push_back(std::get<CommandStatus>(m));
  }
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].seq, 2u);
  EXPECT_EQ(out[1].state, CommandStatus::State::kDone);
  EXPECT_EQ(out[1].ack_seq, 3u) << "the newest cumulative acknowledgement";
  EXPECT_EQ(out[2].seq, 3u);
  EXPECT_EQ(q.stats().statuses_merged, 1u);
}

TEST(DownlinkQueue, OnlyTheNewestStateWaitsAndStatesTakeAtMostTheirShareOfTheLink) {
  DownlinkQueueConfig c = slow();
  c.state_share = 0.25;  // a 1 s state at most every 4 s
  DownlinkQueue q(c);
  int states = 0;
  std::uint64_t last = 0;
  for (double t = 0; t < 40.0 - 1e-9; t += 0.5) {
    q.push(state(static_cast<std::uint64_t>(t * 2) + 1), t);  // 2 Hz
    for (const auto& m : q.take(t)) {
      ++states;
      last = std::get<WorkcellState>(m).header.seq;
    }
  }
  EXPECT_EQ(states, 10) << "40 s at one state per 4 s";
  EXPECT_EQ(last, 73u) << "the newest state of its time, not a stale one";
  EXPECT_GT(q.stats().states_superseded, 60u);
}

TEST(DownlinkQueue, ASlowLinksStatusesCarryOnlyWhatTheStationReadsOfThemButFailuresEverything) {
  DownlinkQueueConfig c = slow();
  c.slim_statuses = true;
  DownlinkQueue q(c);
  q.push(status(1, CommandStatus::State::kDone, 1), 0.0);
  q.push(status(2, CommandStatus::State::kFailed, 2), 0.0);
  std::vector<CommandStatus> out;
  for (double t = 0; t < 5; t += 0.1) {
    for (const auto& m : q.take(t)) out.push_back(std::get<CommandStatus>(m));
  }
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].reason.empty());
  EXPECT_EQ(out[0].wrench_E, (std::array<double, 6>{}));
  EXPECT_EQ(out[1].reason, "a reason");
  EXPECT_EQ(out[1].wrench_E[2], 3.0);
}

TEST(DownlinkQueue, AWaitingAnswerToTheSameEnvironmentRequestIsReplacedByTheNewerOne) {
  DownlinkQueue q(slow());
  q.push(status(1, CommandStatus::State::kFailed, 1), 0.0);  // occupies the link
  EnvironmentUpdate a;
  a.reason = "request";
  a.related_seq = 1;
  a.objects.resize(1);
  EnvironmentUpdate b = a;
  b.objects.resize(2);
  q.push(a, 0.1);
  q.push(b, 0.2);
  std::vector<Message> out;
  for (double t = 0; t < 5; t += 0.1) {
    for (auto& m : q.take(t)) out.push_back(std::move(m));
  }
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(std::get<EnvironmentUpdate>(out[1]).objects.size(), 2u);
  EXPECT_EQ(q.stats().updates_merged, 1u);
}

}  // namespace
}  // namespace teleprog::transport
