// The compact frames of a slow link: every message comes back as it went (the send time to the
// millisecond, the source named from the topic's direction), in far fewer bytes than its full
// frame; what does not decode is rejected with its byte offset, never read past the end.
#include "common/transport/compact_frame.h"

#include "common/transport/link_frame.h"

#include <gtest/gtest.h>

#include <random>

namespace teleprog::transport {
namespace {

CommandStatus done_status() {
  CommandStatus s;
  s.header = {"workcell", 300, 12.3456};
  s.stream_id = 4;
  s.seq = 31;
  s.index_in_stream = 2;
  s.state = CommandStatus::State::kDone;
  s.ack_seq = 33;
  s.termination = "guard";
  s.reason = "guard f_z: -5.02 N >= 5 N";
  s.achieved_pose.p_m = {0.65, -0.150000001, 0.24};
  s.achieved_pose.q_wxyz = {0.0, 1.0, 0.0, 0.0};
  s.wrench_E = {0.1, -0.2, -5.02, 0.001, 0, 0};
  s.echo_sent_s = 10.5;
  return s;
}

WorkcellState state() {
  WorkcellState w;
  w.header = {"workcell", 7, 3.5};
  w.q_rad = {0.1, -1.2, 2.3, 0.0, 1.57, -0.3};
  w.X_WE.p_m = {0.6, 0.1, 0.3};
  w.controller = WorkcellState::Controller::kExecuting;
  w.last_done_seq = 12;
  w.executing_seq = 13;
  w.queued_commands = 4;
  w.gripper_closed = true;
  w.gripper_width_m = 0.0523;
  w.ack_seq = 17;
  w.grasped = "block";
  return w;
}

Message round_trip(const Message& m) {
  const UnpackedFrame back = unpack_compact_frame(pack_compact_frame(m));
  EXPECT_TRUE(back.message.has_value()) << back.error;
  return back.message.value_or(Message{});
}

TEST(CompactFrame, AStatusComesBackFieldForFieldWithTheSourceNamedFromItsDirection) {
  const CommandStatus s = done_status();
  const auto r = std::get<CommandStatus>(round_trip(s));
  EXPECT_EQ(r.header.source, "workcell");
  EXPECT_EQ(r.header.seq, 300u);
  EXPECT_DOUBLE_EQ(r.header.sent_s, 12.346) << "to the millisecond";
  EXPECT_EQ(r.stream_id, s.stream_id);
  EXPECT_EQ(r.seq, s.seq);
  EXPECT_EQ(r.index_in_stream, s.index_in_stream);
  EXPECT_EQ(r.state, s.state);
  EXPECT_EQ(r.ack_seq, s.ack_seq);
  EXPECT_EQ(r.termination, s.termination);
  EXPECT_EQ(r.reason, s.reason);
  EXPECT_EQ(r.achieved_pose.p_m, s.achieved_pose.p_m) << "bit for bit";
  EXPECT_EQ(r.achieved_pose.q_wxyz, s.achieved_pose.q_wxyz);
  EXPECT_EQ(r.wrench_E, s.wrench_E);
  EXPECT_EQ(r.echo_sent_s, s.echo_sent_s);
}

TEST(CompactFrame, AnAcknowledgementTakesAFewBytesBecauseDefaultFieldsCostNone) {
  CommandStatus ack;
  ack.header = {"workcell", 5, 2.0};
  ack.stream_id = 2;
  ack.seq = 9;
  ack.ack_seq = 7;
  EXPECT_LE(pack_compact_frame(ack).size(), 10u);
  const auto r = std::get<CommandStatus>(round_trip(ack));
  EXPECT_EQ(r.achieved_pose.q_wxyz, (std::array<double, 4>{1, 0, 0, 0}));
  EXPECT_EQ(r.wrench_E, (std::array<double, 6>{}));
}

TEST(CompactFrame, AStateWhoseAckIsItsLastDoneCommandAndWhoseHandIsEmptyPaysNothingForEither) {
  WorkcellState plain = state();
  plain.ack_seq = plain.last_done_seq;
  plain.grasped.clear();
  WorkcellState full = state();
  full.ack_seq = (std::uint64_t{1} << 32) + 5;  // a joined station's numbering: a 5-byte varint
  full.grasped.clear();
  const auto w = std::get<WorkcellState>(round_trip(plain));
  EXPECT_EQ(w.ack_seq, 12u) << "read back as the last done command";
  EXPECT_TRUE(w.grasped.empty());
  EXPECT_EQ(pack_compact_frame(full).size(), pack_compact_frame(plain).size() + 5);
  EXPECT_EQ(std::get<WorkcellState>(round_trip(full)).ack_seq, full.ack_seq);
}

TEST(CompactFrame, EveryOtherTopicRoundTrips) {
  const auto w = std::get<WorkcellState>(round_trip(state()));
  EXPECT_EQ(w.q_rad, state().q_rad);
  EXPECT_EQ(w.controller, WorkcellState::Controller::kExecuting);
  EXPECT_EQ(w.last_done_seq, 12u);
  EXPECT_EQ(w.executing_seq, 13u);
  EXPECT_EQ(w.queued_commands, 4u);
  EXPECT_TRUE(w.gripper_closed);
  EXPECT_EQ(w.gripper_width_m, 0.0523);
  EXPECT_EQ(w.ack_seq, 17u);
  EXPECT_EQ(w.grasped, "block");

  EnvironmentUpdate u;
  u.header = {"workcell", 2, 1.0};
  u.reason = "request";
  u.related_seq = 35;
  u.objects = {{"table", {{0.7, 0, 0.045}, {1, 0, 0, 0}}, true}, {"a block not in the dictionary", {}, false}};
  const auto ru = std::get<EnvironmentUpdate>(round_trip(u));
  ASSERT_EQ(ru.objects.size(), 2u);
  EXPECT_EQ(ru.reason, "request");
  EXPECT_EQ(ru.related_seq, 35u);
  EXPECT_EQ(ru.objects[0].X_WO.p_m, u.objects[0].X_WO.p_m);
  EXPECT_EQ(ru.objects[1].name, u.objects[1].name);
  EXPECT_FALSE(ru.objects[1].sensed);

  Alert a;
  a.header = {"workcell", 1, 4.0};
  a.code = "guard not met";
  a.message = "stream 3 command 2 (seq 35) Move failed";
  a.stream_id = 3;
  a.seq = 35;
  const auto ra = std::get<Alert>(round_trip(a));
  EXPECT_EQ(ra.code, a.code);
  EXPECT_EQ(ra.message, a.message);
  EXPECT_EQ(ra.severity, Alert::Severity::kError);

  OperatorControl c;
  c.header = {"station", 3, 5.0};
  c.kind = OperatorControl::Kind::kResume;
  c.seq = 40;
  const auto rc = std::get<OperatorControl>(round_trip(c));
  EXPECT_EQ(rc.header.source, "station");
  EXPECT_EQ(rc.kind, OperatorControl::Kind::kResume);
  EXPECT_EQ(rc.seq, 40u);

  CommandStream s;
  s.header = {"station", 8, 6.0};
  s.stream_id = 2;
  s.first_seq = 5;
  s.commands.push_back({5, "Release", {}, {}});
  const auto rs = std::get<CommandStream>(round_trip(s));
  EXPECT_EQ(rs.first_seq, 5u);
  ASSERT_EQ(rs.commands.size(), 1u);
  EXPECT_EQ(rs.commands[0].op, "Release");
}

TEST(CompactFrame, ARemoteErrorReportKeepsItsContactAndTheSiteBecauseTheRecoveryNeedsThem) {
  // One-round-trip recovery (docs/architecture.md §9): the failure's Alert is the error report;
  // a slow link that dropped it would leave the station to wait and then ask for the environment.
  Alert a;
  a.header = {"workcell", 3, 60.67};
  a.code = "guard_not_met";
  a.message = "guard not met within max displacement";
  a.stream_id = 7;
  a.seq = 28;
  a.X_WE.p_m = {0.688, -0.149, 0.2398};
  a.contact.in_contact = true;
  a.contact.p_W = {0.71, -0.149, 0.095};
  a.contact.n_W = {-1, 0, 0};
  a.environment = true;
  a.objects = {{"block", {{0.688, -0.149, 0.095}, {1, 0, 0, 0}}, true},
               {"wall", {{0.73, -0.15, 0.11}, {1, 0, 0, 0}}, true}};
  const auto r = std::get<Alert>(round_trip(a));
  EXPECT_TRUE(r.contact.in_contact);
  EXPECT_EQ(r.contact.p_W, a.contact.p_W);
  EXPECT_EQ(r.contact.n_W, a.contact.n_W);
  EXPECT_TRUE(r.environment);
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_EQ(r.objects[1].name, "wall");
  EXPECT_EQ(r.objects[0].X_WO.p_m, a.objects[0].X_WO.p_m);
  EXPECT_TRUE(r.objects[0].sensed);
  // An alert without a report costs nothing more than before.
  Alert plain = a;
  plain.contact = {};
  plain.environment = false;
  plain.objects.clear();
  const auto rp = std::get<Alert>(round_trip(plain));
  EXPECT_FALSE(rp.contact.in_contact);
  EXPECT_FALSE(rp.environment);
  EXPECT_TRUE(rp.objects.empty());
  EXPECT_LT(pack_compact_frame(plain).size(), pack_compact_frame(a).size());
}

TEST(CompactFrame, HasNoFrameForTheLocalLinkStatistics) {
  EXPECT_THROW(pack_compact_frame(LinkStatistics{}), std::invalid_argument);
}

TEST(CompactFrame, EveryTruncationIsRejectedWithItsByteOffsetAndTrailingBytesToo) {
  const std::vector<std::uint8_t> bytes = pack_compact_frame(done_status());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const UnpackedFrame r = unpack_compact_frame(cut);
    EXPECT_FALSE(r.message.has_value()) << n;
    EXPECT_EQ(r.error.rfind("byte ", 0), 0u) << r.error;
  }
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_NE(unpack_compact_frame(longer).error.find("trailing"), std::string::npos);
  std::vector<std::uint8_t> bad_topic = bytes;
  bad_topic[0] = static_cast<std::uint8_t>((bad_topic[0] & 0xf8) | 7);
  EXPECT_NE(unpack_compact_frame(bad_topic).error.find("unknown topic"), std::string::npos);
}

TEST(CompactFrame, RandomBytesNeverCrash) {
  std::mt19937 rng(5);
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> bytes(rng() % 40);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    const UnpackedFrame r = unpack_compact_frame(bytes);
    EXPECT_TRUE(r.message.has_value() || !r.error.empty());
  }
}

TEST(LinkFrame, ASlowLinksFramesAreCompactAndTheThresholdIsSixtyFourKilobitsPerSecond) {
  EXPECT_EQ(frame_format_for(80), FrameFormat::kCompact);
  EXPECT_EQ(frame_format_for(1200), FrameFormat::kCompact);
  EXPECT_EQ(frame_format_for(64000), FrameFormat::kCompact);
  EXPECT_EQ(frame_format_for(64001), FrameFormat::kFull);
  EXPECT_EQ(frame_format_for(0), FrameFormat::kFull) << "unlimited";
  const LinkFrame f = to_link_frame(Message{done_status()}, FrameFormat::kCompact);
  ASSERT_TRUE(std::holds_alternative<CompactFrame>(f));
  EXPECT_EQ(topic_of(f), Topic::kCommandStatus);
  EXPECT_EQ(std::get<CommandStatus>(from_link_frame(f)).reason, done_status().reason);
  EXPECT_EQ(compact_frame_size(Message{done_status()}), std::get<CompactFrame>(f).bytes.size());
}

}  // namespace
}  // namespace teleprog::transport
