#include "link_emulator/link/in_memory_link.h"

#include "common/time/clock.h"

#include <gtest/gtest.h>

#include <cmath>

namespace teleprog::link {
namespace {

using transport::CommandStatus;
using transport::CommandStream;
using transport::Direction;
using transport::Message;

LinkProfile delay_profile(double delay_s) {
  LinkProfile profile;
  profile.name = "test";
  profile.uplink.delay_s = delay_s;
  profile.downlink.delay_s = delay_s;
  return profile;
}

CommandStream stream(std::uint64_t seq) {
  CommandStream s;
  s.header = {"station", seq, 0.0};
  s.stream_id = seq;
  s.first_seq = 10 * seq;
  transport::WireCommand cmd;
  cmd.seq = 10 * seq;
  cmd.op = "Slide";
  transport::CommandArg arg;
  arg.kind = transport::CommandArg::Kind::kScalar;
  arg.scalars = {{-1.0, "F_slide"}};
  cmd.args = {arg};
  s.commands = {cmd};
  return s;
}

TEST(InMemoryLink, WorkcellTakesTheStationsCommandStreamExactlyOneDelayLater) {
  time::SimulatedClock clock(2.0);
  InMemoryLink link(delay_profile(1.28), 1, clock);
  ASSERT_TRUE(link.station().publish(stream(1)));
  EXPECT_TRUE(link.workcell().take().empty());
  clock.advance_to(std::nextafter(2.0 + 1.28, 0.0));
  EXPECT_TRUE(link.workcell().take().empty());
  ASSERT_TRUE(link.next_delivery_time().has_value());
  EXPECT_EQ(*link.next_delivery_time(), 2.0 + 1.28);
  clock.advance_to(2.0 + 1.28);
  const auto got = link.workcell().take();
  ASSERT_EQ(got.size(), 1u);
  const auto* s = std::get_if<CommandStream>(&got[0]);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->stream_id, 1u);
  ASSERT_EQ(s->commands.size(), 1u);
  EXPECT_EQ(s->commands[0].op, "Slide");
  EXPECT_EQ(s->commands[0].args[0].scalars[0].symbol, "F_slide");
  EXPECT_TRUE(link.station().take().empty());  // nothing comes back to the sender
  EXPECT_TRUE(link.workcell().take().empty());  // taken once
  EXPECT_FALSE(link.next_delivery_time().has_value());

  ASSERT_EQ(link.records().size(), 1u);
  const MessageRecord& r = link.records()[0];
  EXPECT_EQ(r.direction, "uplink");
  EXPECT_EQ(r.topic, "teleprog/CommandStream");
  EXPECT_EQ(r.sequence, 1u);
  EXPECT_EQ(r.bytes, transport::estimate_wire_size(Message(stream(1))));
  EXPECT_EQ(r.sent_s, 2.0);
  ASSERT_TRUE(r.delivered_s.has_value());
  EXPECT_EQ(*r.delivered_s, 2.0 + 1.28);
  EXPECT_EQ(r.drop_reason, "");
}

TEST(InMemoryLink, InjectedSizeFunctionSetsTheSerialisationTime) {
  time::SimulatedClock clock;
  LinkProfile profile = delay_profile(0.5);
  profile.uplink.bandwidth_bps = 80000;  // fast enough for full frames (kCompactFramingMaxBps)
  profile.uplink.framing_overhead_bytes = 100;
  InMemoryLink link(profile, 1, clock, [](const Message&) { return std::size_t{9900}; });
  ASSERT_TRUE(link.station().publish(stream(1)));
  // (9900 + 100) bytes * 8 / 80000 bit/s = 1 s on the wire, then 0.5 s of delay.
  ASSERT_TRUE(link.next_delivery_time().has_value());
  EXPECT_EQ(*link.next_delivery_time(), 1.5);
  clock.advance_to(1.4999);
  EXPECT_TRUE(link.workcell().take().empty());
  clock.advance_to(1.5);
  EXPECT_EQ(link.workcell().take().size(), 1u);
  EXPECT_EQ(link.records()[0].bytes, 9900u);
}

TEST(InMemoryLink, ASlowDirectionCarriesCompactFramesAndChargesTheirBytes) {
  time::SimulatedClock clock;
  LinkProfile profile = delay_profile(0.5);
  profile.uplink.bandwidth_bps = 80;  // an acoustic modem: compact frames
  InMemoryLink link(profile, 1, clock, [](const Message&) { return std::size_t{9900}; });
  const CommandStream s = stream(1);
  ASSERT_TRUE(link.station().publish(s));
  const std::size_t bytes = transport::compact_frame_size(Message{s});
  EXPECT_EQ(link.records()[0].bytes, bytes) << "not the full frame's size";
  EXPECT_LT(bytes, 40u);
  clock.advance_to(8.0 * static_cast<double>(bytes) / 80 + 0.5);
  const auto got = link.workcell().take();
  ASSERT_EQ(got.size(), 1u);
  const auto& r = std::get<CommandStream>(got[0]);
  EXPECT_EQ(r.header.source, "station") << "named from the direction: no source string crossed";
  EXPECT_EQ(r.commands.size(), s.commands.size());
  EXPECT_EQ(r.first_seq, s.first_seq);
}

TEST(InMemoryLink, DownlinkCarriesWorkcellMessagesToTheStation) {
  time::SimulatedClock clock;
  InMemoryLink link(delay_profile(0.25), 1, clock);
  CommandStatus status;
  status.header = {"workcell", 3, 0.0};
  status.state = CommandStatus::State::kDone;
  ASSERT_TRUE(link.workcell().publish(status));
  clock.advance_to(0.25);
  EXPECT_TRUE(link.workcell().take().empty());
  const auto got = link.station().take();
  ASSERT_EQ(got.size(), 1u);
  ASSERT_TRUE(std::holds_alternative<CommandStatus>(got[0]));
  EXPECT_EQ(std::get<CommandStatus>(got[0]).state, CommandStatus::State::kDone);
  EXPECT_EQ(link.records()[0].direction, "downlink");
  EXPECT_EQ(link.records()[0].sequence, 3u);
}

TEST(InMemoryLink, PublishingTheWrongDirectionIsRefusedAndSendsNothing) {
  time::SimulatedClock clock;
  InMemoryLink link(delay_profile(0.0), 1, clock);
  EXPECT_FALSE(link.station().publish(CommandStatus{}));
  EXPECT_FALSE(link.station().publish(transport::WorkcellState{}));
  EXPECT_FALSE(link.workcell().publish(CommandStream{}));
  EXPECT_FALSE(link.workcell().publish(transport::OperatorControl{}));
  EXPECT_FALSE(link.station().publish(transport::LinkStatistics{}));  // local: never crosses
  EXPECT_FALSE(link.workcell().publish(transport::LinkStatistics{}));
  EXPECT_TRUE(link.records().empty());
  EXPECT_TRUE(link.station().take().empty());
  EXPECT_TRUE(link.workcell().take().empty());
  EXPECT_TRUE(link.station().publish(transport::OperatorControl{}));
  EXPECT_TRUE(link.workcell().publish(transport::Alert{}));
}

TEST(InMemoryLink, AStreamTheFarSideCouldNotDecodeIsRefusedAndSendsNothing) {
  // Each stream crosses packed by the compact codec (link_frame.h); one beyond the codec's
  // bounds would not decode on the far side, so it never enters the link.
  time::SimulatedClock clock;
  InMemoryLink link(delay_profile(0.0), 1, clock);
  CommandStream s = stream(1);
  s.commands[0].args.resize(transport::kMaxArgsPerCommand + 1);
  EXPECT_FALSE(link.station().publish(s));
  EXPECT_TRUE(link.records().empty());
  EXPECT_TRUE(link.workcell().take().empty());
}

TEST(InMemoryLink, WhatArrivesIsTheDecodedFrameEqualToWhatWasSent) {
  time::SimulatedClock clock;
  InMemoryLink link(delay_profile(0.0), 1, clock);
  CommandStream s = stream(2);
  s.closes_stream = false;
  s.retransmission = true;
  s.commands[0].args[0].scalars[0].coef = 0.1 + 0.2;  // not a short decimal: sent raw, bit for bit
  ASSERT_TRUE(link.station().publish(s));
  const auto got = link.workcell().take();
  ASSERT_EQ(got.size(), 1u);
  const auto& r = std::get<CommandStream>(got[0]);
  EXPECT_EQ(r.header.source, "station");
  EXPECT_EQ(r.header.seq, 2u);
  EXPECT_FALSE(r.closes_stream);
  EXPECT_TRUE(r.retransmission);
  EXPECT_EQ(r.commands[0].seq, 20u);
  EXPECT_EQ(r.commands[0].args[0].scalars[0].coef, 0.1 + 0.2);
  EXPECT_EQ(r.commands[0].args[0].scalars[0].symbol, "F_slide");
}

TEST(InMemoryLink, ExecutorJumpingToNextDeliveryGetsEverythingInOrder) {
  time::SimulatedClock clock;
  LinkProfile profile = delay_profile(1.1);
  profile.uplink.bandwidth_bps = 1200;
  profile.uplink.jitter = {JitterSpec::Distribution::kNormal, 0.05, false};
  InMemoryLink link(profile, 5, clock);
  for (std::uint64_t k = 1; k <= 20; ++k) {
    ASSERT_TRUE(link.station().publish(stream(k)));
    clock.advance_by(0.1);
  }
  std::vector<std::uint64_t> order;
  while (const auto next = link.next_delivery_time()) {
    if (*next > clock.now_s()) clock.advance_to(*next);
    for (const Message& m : link.workcell().take()) order.push_back(transport::header_of(m).seq);
  }
  ASSERT_EQ(order.size(), 20u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i + 1);
  for (const MessageRecord& r : link.records()) {
    ASSERT_TRUE(r.delivered_s.has_value());
    EXPECT_GE(*r.delivered_s, r.sent_s + 1.1);
  }
  const auto stats = link.statistics(Direction::kUplink);
  EXPECT_EQ(stats.profile, "test");
  EXPECT_EQ(stats.direction, "uplink");
  EXPECT_EQ(stats.offered, 20u);
  EXPECT_EQ(stats.delivered, 20u);
  EXPECT_GT(stats.mean_latency_s, 1.1);
  EXPECT_EQ(link.statistics(Direction::kDownlink).offered, 0u);
  EXPECT_THROW(link.statistics(Direction::kLocal), std::invalid_argument);
}

TEST(InMemoryLink, DroppedMessagesAreRecordedWithTheirReasonAndDuplicatesDeliveredTwice) {
  time::SimulatedClock clock;
  LinkProfile profile = delay_profile(0.1);
  profile.uplink.loss.probability = 1.0;
  profile.downlink.duplicate_probability = 1.0;
  InMemoryLink link(profile, 1, clock);
  ASSERT_TRUE(link.station().publish(stream(1)));
  CommandStatus status;
  status.header.seq = 4;
  ASSERT_TRUE(link.workcell().publish(status));
  clock.advance_to(1.0);
  EXPECT_TRUE(link.workcell().take().empty());
  EXPECT_EQ(link.station().take().size(), 2u);  // the original and its copy

  const auto completed = link.take_completed_records();
  ASSERT_EQ(completed.size(), 2u);  // one row per message, none for the copy
  EXPECT_EQ(completed[0].direction, "uplink");
  EXPECT_FALSE(completed[0].delivered_s.has_value());
  EXPECT_EQ(completed[0].drop_reason, "loss");
  EXPECT_EQ(completed[1].direction, "downlink");
  EXPECT_EQ(*completed[1].delivered_s, 0.1);
  EXPECT_TRUE(link.take_completed_records().empty());
  EXPECT_EQ(link.statistics(Direction::kUplink).dropped_loss, 1u);
  EXPECT_EQ(link.statistics(Direction::kDownlink).duplicated, 1u);
}

TEST(InMemoryLink, EarthMoonRoundTripIsTwiceTheLightTimePlusSerialisation) {
  const LinkProfile profile =
      load_profile(std::string(TELEPROG_SOURCE_DIR) + "/configs/links/earth_moon.yaml");
  time::SimulatedClock clock;
  InMemoryLink link(profile, 1, clock);
  const Message command = stream(1);
  ASSERT_TRUE(link.station().publish(command));
  ASSERT_TRUE(link.next_delivery_time().has_value());
  clock.advance_to(*link.next_delivery_time());
  ASSERT_EQ(link.workcell().take().size(), 1u);
  CommandStatus ack;
  ack.header.seq = 1;
  ASSERT_TRUE(link.workcell().publish(ack));
  ASSERT_TRUE(link.next_delivery_time().has_value());
  clock.advance_to(*link.next_delivery_time());
  ASSERT_EQ(link.station().take().size(), 1u);
  const double serialisation_s =
      link.link().uplink().serialisation_time_s(transport::estimate_wire_size(command)) +
      link.link().downlink().serialisation_time_s(transport::estimate_wire_size(Message(ack)));
  EXPECT_NEAR(clock.now_s(), 2.56 + serialisation_s, 1e-12);  // rounding of four additions
  EXPECT_LT(serialisation_s, 0.005);  // a few hundred bytes at 2 Mbit/s
}

TEST(InMemoryLink, SameSeedReproducesTheRun) {
  const auto run = [](std::uint64_t seed) {
    time::SimulatedClock clock;
    LinkProfile profile = delay_profile(0.2);
    profile.uplink.loss.probability = 0.3;
    profile.uplink.jitter = {JitterSpec::Distribution::kUniform, 0.3, true};
    InMemoryLink link(profile, seed, clock);
    for (std::uint64_t k = 1; k <= 200; ++k) {
      link.station().publish(stream(k));
      clock.advance_by(0.05);
      link.workcell().take();
    }
    clock.advance_by(10.0);
    link.update();
    return link.records();
  };
  const auto a = run(3), b = run(3), c = run(4);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].delivered_s, b[i].delivered_s);
    EXPECT_EQ(a[i].drop_reason, b[i].drop_reason);
    differs = differs || a[i].delivered_s != c[i].delivered_s;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace teleprog::link
