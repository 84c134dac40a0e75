#include "idl/dds/convert.h"
#include "idl/dds/dds_endpoint.h"

#include "common/transport/command_codec.h"

#include <gtest/gtest.h>

namespace teleprog::dds {
namespace {

transport::CommandStream sample_stream() {
  transport::CommandStream s;
  s.header = {"station", 7, 12.5};
  s.stream_id = 3;
  s.first_seq = 17;
  s.closes_stream = false;
  s.retransmission = true;
  transport::WireCommand c;
  c.seq = 17;
  c.op = "GuardForce";
  transport::CommandArg a;
  a.kind = transport::CommandArg::Kind::kVector;
  a.scalars = {{0.04, "F_stick"}, {0, ""}, {-1, "F_slide"}};
  transport::CommandArg label;
  label.kind = transport::CommandArg::Kind::kLabel;
  label.text = "tf1";
  label.frame = "KB";
  c.args = {a, label};
  c.groups = {1, 1};
  s.commands.push_back(c);
  return s;
}

TEST(Convert, CommandStreamRoundTripsThroughIdlLosslessly) {
  const auto s = sample_stream();
  const auto back = from_idl(to_idl(s));
  EXPECT_EQ(back.header.source, "station");
  EXPECT_EQ(back.header.seq, 7u);
  EXPECT_EQ(back.header.sent_s, 12.5);
  EXPECT_EQ(back.stream_id, 3u);
  EXPECT_EQ(back.first_seq, 17u);
  EXPECT_FALSE(back.closes_stream);
  EXPECT_TRUE(back.retransmission);
  ASSERT_EQ(back.commands.size(), 1u);
  const auto& c = back.commands[0];
  EXPECT_EQ(c.op, "GuardForce");
  ASSERT_EQ(c.args.size(), 2u);
  EXPECT_EQ(c.args[0].kind, transport::CommandArg::Kind::kVector);
  EXPECT_EQ(c.args[0].scalars[0].coef, 0.04);
  EXPECT_EQ(c.args[0].scalars[0].symbol, "F_stick");
  EXPECT_EQ(c.args[0].scalars[2].symbol, "F_slide");
  EXPECT_EQ(c.args[1].text, "tf1");
  EXPECT_EQ(c.args[1].frame, "KB");
  EXPECT_EQ(c.groups, (std::vector<std::uint32_t>{1, 1}));
}

TEST(Convert, StatusStateAndPoseRoundTrip) {
  transport::CommandStatus st;
  st.state = transport::CommandStatus::State::kFailed;
  st.reason = "guard not met within 0.02 m";
  st.achieved_pose.p_m = {0.1, 0.2, 0.3};
  st.achieved_pose.q_wxyz = {0, 1, 0, 0};
  st.wrench_E = {1, 2, 3, 4, 5, 6};
  st.ack_seq = 42;
  const auto back = from_idl(to_idl(st));
  EXPECT_EQ(back.state, transport::CommandStatus::State::kFailed);
  EXPECT_EQ(back.reason, st.reason);
  EXPECT_EQ(back.achieved_pose.p_m, st.achieved_pose.p_m);
  EXPECT_EQ(back.achieved_pose.q_wxyz, st.achieved_pose.q_wxyz);
  EXPECT_EQ(back.wrench_E, st.wrench_E);
  EXPECT_EQ(back.ack_seq, 42u);
}

TEST(Convert, EveryOtherMessageRoundTrips) {
  transport::WorkcellState ws;
  ws.q_rad = {1, 2, 3, 4, 5, 6};
  ws.controller = transport::WorkcellState::Controller::kHolding;
  ws.gripper_closed = true;
  EXPECT_EQ(from_idl(to_idl(ws)).controller, transport::WorkcellState::Controller::kHolding);
  EXPECT_EQ(from_idl(to_idl(ws)).q_rad, ws.q_rad);
  transport::EnvironmentUpdate eu;
  eu.objects.push_back({"block", {{1, 2, 3}, {1, 0, 0, 0}}, true});
  EXPECT_EQ(from_idl(to_idl(eu)).objects.at(0).name, "block");
  transport::Alert al;
  al.code = "safety_force";
  al.severity = transport::Alert::Severity::kWarning;
  EXPECT_EQ(from_idl(to_idl(al)).severity, transport::Alert::Severity::kWarning);
  transport::OperatorControl oc;
  oc.kind = transport::OperatorControl::Kind::kResync;
  EXPECT_EQ(from_idl(to_idl(oc)).kind, transport::OperatorControl::Kind::kResync);
  transport::LinkStatistics ls;
  ls.dropped_queue = 5;
  EXPECT_EQ(from_idl(to_idl(ls)).dropped_queue, 5u);
}

TEST(Convert, OversizedSequencesAndUnknownEnumsAreRejectedNamingTheField) {
  auto big = to_idl(sample_stream());
  big.body().resize(transport::kMaxStreamBodyBytes + 1);
  try {
    from_idl(big);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "CommandStream.body: 32769 elements exceed the IDL bound of 32768");
  }
  auto cut = to_idl(sample_stream());
  cut.body().pop_back();
  try {
    from_idl(cut);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("CommandStream.body: byte ", 0), 0u) << e.what();
  }
  auto status = to_idl(transport::CommandStatus{});
  status.state(9);
  try {
    from_idl(status);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "CommandStatus.state: unknown value 9");
  }
}

TEST(SerializedSize, IsTheExactCdrSizeAndTheEstimateBoundsIt) {
  const transport::Message m{sample_stream()};
  const std::size_t exact = serialized_size(m);
  EXPECT_GT(exact, 40u);
  EXPECT_GE(transport::estimate_wire_size(m), exact);
  // One more command grows the CDR size by exactly its packed bytes (the body is octets).
  auto s = sample_stream();
  s.commands.push_back(s.commands[0]);
  s.commands.back().seq = s.commands[0].seq + 1;
  EXPECT_EQ(serialized_size(transport::Message{s}),
            exact + transport::pack_stream_body(s).size() - transport::pack_stream_body(sample_stream()).size());
}

}  // namespace
}  // namespace teleprog::dds
