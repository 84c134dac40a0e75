// The link gateway's frames: every message crosses the modelled link and comes back as it was
// (a command stream through the compact codec, bit for bit); what would not decode on the far
// side is refused on the near side, naming the field.
#include "common/transport/link_frame.h"

#include "common/transport/command_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace teleprog::transport {
namespace {

CommandStream stream_with_gap_and_odd_numbers() {
  CommandStream s;
  s.header = {"station", 9, 3.25};
  s.stream_id = 4;
  s.first_seq = 30;
  s.closes_stream = false;
  s.retransmission = true;
  WireCommand force;
  force.seq = 30;
  force.op = "Force";
  CommandArg f;
  f.kind = CommandArg::Kind::kVector;
  f.scalars = {{0, ""}, {std::numeric_limits<double>::quiet_NaN(), ""}, {-1, "F_slide"}};
  force.args = {f, CommandArg{}};
  WireCommand label;
  label.seq = 32;  // a gap: explicit seqs in the packed body
  label.op = "AssignFrame";
  label.args.resize(1);
  label.args[0].kind = CommandArg::Kind::kLabel;
  label.args[0].text = "a label outside the dictionary";
  s.commands = {force, label};
  return s;
}

TEST(LinkFrame, ACommandStreamCrossesAsItsHeaderAndPackedBody) {
  const CommandStream s = stream_with_gap_and_odd_numbers();
  const LinkFrame frame = to_link_frame(Message{s});
  ASSERT_EQ(topic_of(frame), Topic::kCommandStream);
  const auto& packed = std::get<PackedCommandStream>(frame);
  EXPECT_EQ(packed.header.source, "station");
  EXPECT_EQ(packed.body, pack_stream_body(s));

  const Message back = from_link_frame(frame);
  const auto& r = std::get<CommandStream>(back);
  EXPECT_EQ(r.header.seq, 9u);
  EXPECT_EQ(r.header.sent_s, 3.25);
  EXPECT_EQ(r.stream_id, 4u);
  EXPECT_EQ(r.first_seq, 30u);
  EXPECT_FALSE(r.closes_stream);
  EXPECT_TRUE(r.retransmission);
  ASSERT_EQ(r.commands.size(), 2u);
  EXPECT_EQ(r.commands[1].seq, 32u);
  EXPECT_TRUE(std::isnan(r.commands[0].args[0].scalars[1].coef));
  EXPECT_EQ(r.commands[0].args[0].scalars[2].symbol, "F_slide");
  EXPECT_EQ(r.commands[1].args[0].text, "a label outside the dictionary");
}

TEST(LinkFrame, EveryOtherTopicCrossesAsItIs) {
  CommandStatus status;
  status.reason = "guard not met";
  status.ack_seq = 12;
  const auto s = std::get<CommandStatus>(from_link_frame(to_link_frame(Message{status})));
  EXPECT_EQ(s.reason, "guard not met");
  EXPECT_EQ(s.ack_seq, 12u);
  EnvironmentUpdate update;
  update.objects.push_back({"block", {}, true});
  EXPECT_EQ(topic_of(to_link_frame(Message{update})), Topic::kEnvironmentUpdate);
  EXPECT_EQ(std::get<EnvironmentUpdate>(from_link_frame(to_link_frame(Message{update}))).objects[0].name,
            "block");
  OperatorControl control;
  control.kind = OperatorControl::Kind::kAbort;
  EXPECT_EQ(std::get<OperatorControl>(from_link_frame(to_link_frame(Message{control}))).kind,
            OperatorControl::Kind::kAbort);
}

TEST(LinkFrame, AStreamTheFarSideCouldNotDecodeIsRefusedNamingTheField) {
  CommandStream s = stream_with_gap_and_odd_numbers();
  s.commands[1].args.resize(kMaxArgsPerCommand + 1);
  try {
    to_link_frame(Message{s});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "CommandStream.commands[1].args: 13 elements exceed the bound of 12");
  }
  s = stream_with_gap_and_odd_numbers();
  s.commands[0].groups = {2, 40};
  EXPECT_EQ(packing_error(s),
            "commands[0].groups[1]: a group of 40 arguments exceeds the bound of 12");
  s.commands[0].args[1].text.assign(kMaxStreamBodyBytes, 'x');
  s.commands[0].groups.clear();
  try {
    pack_for_link(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CommandStreamFrame.body: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exceed the bound of 32768"), std::string::npos) << e.what();
  }
}

TEST(LinkFrame, EveryStreamWithinTheBoundsPacksToWhatDecodes) {
  CommandStream s = stream_with_gap_and_odd_numbers();
  s.commands.resize(kMaxCommandsPerMessage, s.commands[0]);
  for (std::size_t i = 0; i < s.commands.size(); ++i) s.commands[i].seq = s.first_seq + i;
  s.commands[0].args.resize(kMaxArgsPerCommand);
  s.commands[0].args[3].scalars.resize(kMaxScalarsPerArg);
  s.commands[0].groups.assign(kMaxGroupsPerCommand, 2);
  EXPECT_EQ(packing_error(s), "");
  const auto back = std::get<CommandStream>(from_link_frame(to_link_frame(Message{s})));
  EXPECT_EQ(back.commands.size(), kMaxCommandsPerMessage);
  EXPECT_EQ(back.commands[0].args[3].scalars.size(), kMaxScalarsPerArg);
}

TEST(LinkFrame, ACorruptBodyIsAnErrorNamingTheByte) {
  LinkFrame frame = to_link_frame(Message{stream_with_gap_and_odd_numbers()});
  std::get<PackedCommandStream>(frame).body.pop_back();
  try {
    from_link_frame(frame);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("CommandStreamFrame.body: byte ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace teleprog::transport
