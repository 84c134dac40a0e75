// The dds adapter's conversions: every message round-trips through its IDL type; a command
// stream is typed down to every argument (a Move's p and o are IDL fields a DDS tool reads), the
// mapping is lossless for every construct, what the IDL cannot carry is rejected naming the
// field, and the link frame keeps the byte figures of the compact codec.
#include "idl/dds/convert.h"
#include "idl/dds/dds_endpoint.h"

#include "common/lang/parser.h"
#include "common/lang/printer.h"
#include "common/lang/wire.h"
#include "common/transport/command_codec.h"
#include "tests/common/lang/lang_test_util.h"

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace teleprog::dds {
namespace {

using ::testing::HasSubstr;

// Every construct of the language (docs/command_language.md §3) and the link check's Ping.
constexpr const char* kEveryConstruct = R"(Stream 3 seq 17 {
  Tolerance (0.002, 0.02; 0.005, 0.05)
  Contact (vertex, face)
  LabelContactPt (cp1)
  TrackContactPt (cp2)
  LabelNormal (n1)
  LabelVector (x1, <1, 0, 0>)
  LabelVector (y1, 0)
  CreateFrame (tf1:KB; cp1:KB; x1:WST; y1:KB, n1:KB)
  AssignFrame (tf1)
  AssignMode (P, P, F, F, P, P)
  Force (<0, 0, -F_slide>, 0)
  Velocity (<0, 0.01, 0>, x1)
  Time (2.5)
  GuardPosition (<0, 0, 0.004>, 0)
  GuardForce (0, <0.04*F_stick, 0, 0>)
  GuardAcceleration (<0, 0, 2>, <0, 0, -0>)
  Move (<0.03988, 0.00293, -0.12421>, <-3e-05, 0.00059, -0.00251>)
  Slide (<0, 0.05, 0>)
  Pivot (edge, face; 0.04; <-0.3, 0, 0>)
  Grasp (peg.side1, peg.side2)
  Insert (peg.tip, block.hole1; <0, 0, -1>; 0.03, 0.0001; F_push)
  Release ()
  FreeSpace ()
}
)";

transport::CommandStream every_construct_stream() {
  const auto r = lang::parse(kEveryConstruct);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : lang::format(r.diagnostics[0]));
  transport::CommandStream s = lang::to_wire(r.program.streams.at(0));
  s.header = {"station", 7, 12.5};
  s.closes_stream = false;
  s.retransmission = true;
  return s;
}

transport::WireCommand wire_of(const std::string& text) {
  auto r = lang::parse_command(text);
  EXPECT_TRUE(r.ok()) << text;
  return lang::to_wire(r.command);
}

transport::CommandStream stream_of(std::vector<transport::WireCommand> commands) {
  transport::CommandStream s;
  s.header = {"station", 1, 0.0};
  s.stream_id = 1;
  s.first_seq = 1;
  for (std::size_t i = 0; i < commands.size(); ++i) commands[i].seq = 1 + i;
  s.commands = std::move(commands);
  return s;
}

// The message of the std::invalid_argument that `convert` throws ("" and a failure if none).
template <typename F>
std::string error_of(F convert) {
  try {
    convert();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

std::string to_idl_error(const transport::CommandStream& s) { return error_of([&] { to_idl(s); }); }
std::string from_idl_error(const msg::CommandStream& s) { return error_of([&] { from_idl(s); }); }

// Through the generated CDR serialiser and back, as a DDS reader gets it.
template <typename Support = msg::CommandStreamPubSubType, typename T>
T through_cdr(const T& m) {
  Support support;
  T copy = m;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&copy)());
  EXPECT_TRUE(support.serialize(&copy, &payload));
  T back;
  EXPECT_TRUE(support.deserialize(&payload, &back));
  return back;
}

TEST(ConvertTypeSupport, ASampleWithABadEncapsulationIsDroppedNotThrownIntoTheReader) {
  // The input tests/fuzz/fuzz_idl found: an OperatorControl payload whose encapsulation is not CDR.
  const unsigned char bytes[] = {0x00, 0x65, 0x01, 0x72, 0x46, 0x65, 0x53, 0x70, 0x61};
  eprosima::fastrtps::rtps::SerializedPayload_t payload(sizeof bytes);
  std::memcpy(payload.data, bytes, sizeof bytes);
  payload.length = sizeof bytes;
  msg::OperatorControl sample;
  msg::OperatorControlPubSubType generated;
  EXPECT_THROW(generated.deserialize(&payload, &sample), eprosima::fastcdr::exception::Exception);
  IdlOf<transport::OperatorControl>::Support guarded;
  EXPECT_FALSE(guarded.deserialize(&payload, &sample));
}

lang::Stream decoded(const transport::CommandStream& wire) {
  const auto d = lang::from_wire(wire);
  EXPECT_TRUE(d.ok()) << d.error;
  return d.ok() ? *d.value : lang::Stream{};
}

TEST(ConvertCommands, AMovesPositionAndOrientationAreIdlFields) {
  const auto typed = to_idl(stream_of({wire_of("Move (<0.1, 0, 0.2>, <0, 0, 0.5>)")}));
  ASSERT_EQ(typed.commands().size(), 1u);
  const msg::CommandArgs& args = typed.commands()[0].args();
  ASSERT_EQ(args._d(), msg::OP_MOVE);
  EXPECT_EQ(args.move().p().form(), msg::VECTOR_LITERAL);
  EXPECT_EQ(args.move().p().xyz(), (std::array<double, 3>{0.1, 0, 0.2}));
  EXPECT_EQ(args.move().o().xyz(), (std::array<double, 3>{0, 0, 0.5}));
  EXPECT_EQ(typed.commands()[0].seq(), 1u);
}

TEST(ConvertCommands, SymbolicForcesStayCoefAndSymbol) {
  const auto typed = to_idl(stream_of({wire_of("Force (<0, 0, -F_slide>, 0)"),
                                       wire_of("GuardForce (0, <0.04*F_stick, 0, 0>)")}));
  const auto& f = typed.commands()[0].args().force().f().xyz()[2];
  EXPECT_EQ(f.coef(), -1.0);
  EXPECT_EQ(f.symbol(), "F_slide");
  EXPECT_EQ(typed.commands()[0].args().force().tau().form(), msg::VECTOR_ZERO);
  const auto& tau = typed.commands()[1].args().guard_force().tau().xyz()[0];
  EXPECT_EQ(tau.coef(), 0.04);
  EXPECT_EQ(tau.symbol(), "F_stick");
}

TEST(ConvertCommands, EveryConstructRoundTripsThroughCdrAsTheSameProgram) {
  const auto wire = every_construct_stream();
  const auto back = from_idl(through_cdr(to_idl(wire)));
  EXPECT_EQ(back.header.source, "station");
  EXPECT_EQ(back.header.seq, 7u);
  EXPECT_EQ(back.header.sent_s, 12.5);
  EXPECT_EQ(back.stream_id, 3u);
  EXPECT_EQ(back.first_seq, 17u);
  EXPECT_FALSE(back.closes_stream);
  EXPECT_TRUE(back.retransmission);
  const lang::Stream original = decoded(wire);
  const lang::Stream received = decoded(back);
  ASSERT_EQ(received.commands.size(), original.commands.size());
  for (std::size_t i = 0; i < original.commands.size(); ++i) {
    EXPECT_TRUE(lang::equivalent(original.commands[i], received.commands[i]))
        << lang::print(original.commands[i]) << " came back as " << lang::print(received.commands[i]);
  }
  EXPECT_TRUE(lang::equivalent(original, received));
}

TEST(ConvertCommands, RandomCommandsOfEveryConstructRoundTripBitForBit) {
  std::mt19937_64 rng(20261216);
  for (int op = 0; op < lang::kOpCount; ++op) {
    for (int k = 0; k < 200; ++k) {
      lang::Command c = lang::testing::random_command(rng, static_cast<lang::Op>(op));
      c.seq = rng();
      const transport::WireCommand w = lang::to_wire(c);
      const auto back = lang::from_wire(from_idl(to_idl(w)));
      ASSERT_TRUE(back.ok()) << lang::print(c) << ": " << back.error;
      ASSERT_TRUE(lang::equivalent(c, *back.value)) << lang::print(c);
    }
  }
}

TEST(ConvertCommands, TheZeroShorthandKeepsItsFormAndItsSign) {
  auto w = wire_of("Slide (0)");
  w.args[0].scalars[0].coef = -0.0;
  const auto typed = to_idl(w);
  EXPECT_EQ(typed.args().slide().p().form(), msg::VECTOR_ZERO);
  const auto back = from_idl(typed);
  ASSERT_EQ(back.args.at(0).kind, transport::CommandArg::Kind::kScalar);
  EXPECT_TRUE(std::signbit(back.args[0].scalars.at(0).coef));
}

TEST(ConvertCommands, PingCarriesItsNumberAndAnOptionalPayload) {
  transport::WireCommand ping;
  ping.op = "Ping";
  ping.args.resize(1);
  ping.args[0].scalars = {{3, ""}};
  auto typed = to_idl(ping);
  EXPECT_EQ(typed.args().ping().number(), 3.0);
  auto back = from_idl(typed);
  EXPECT_EQ(back.op, "Ping");
  ASSERT_EQ(back.args.size(), 1u);
  ping.args.resize(2);
  ping.args[1].kind = transport::CommandArg::Kind::kWord;
  ping.args[1].text = "xxxx";
  back = from_idl(to_idl(ping));
  ASSERT_EQ(back.args.size(), 2u);
  EXPECT_EQ(back.args[1].text, "xxxx");
}

TEST(ConvertCommands, ValuesTheLanguageRejectsTravelForTheWorkcellToJudge) {
  // The IDL carries a NaN and an unknown symbol; lang::from_wire (the workcell) rejects them
  // with a reason, as it would from any sender.
  auto w = wire_of("Force (<0, 0, -F_slide>, 0)");
  w.args[0].scalars[0].coef = std::numeric_limits<double>::quiet_NaN();
  w.args[0].scalars[2].symbol = "F_magic";
  const auto back = from_idl(to_idl(w));
  EXPECT_TRUE(std::isnan(back.args[0].scalars[0].coef));
  EXPECT_EQ(back.args[0].scalars[2].symbol, "F_magic");
  EXPECT_THAT(lang::from_wire(back).error, HasSubstr("not a finite number"));
}

TEST(ConvertCommandErrors, WhatTheIdlCannotCarryIsRejectedNamingTheFieldAndTheValue) {
  auto unknown = wire_of("Release ()");
  unknown.op = "Teleport";
  EXPECT_EQ(to_idl_error(stream_of({unknown})), "CommandStream.commands[0].op: unknown construct 'Teleport'");

  auto word = wire_of("Move (<0.1, 0, 0.2>, 0)");
  word.args[1] = wire_of("Contact (edge, face)").args[0];
  EXPECT_EQ(to_idl_error(stream_of({wire_of("Release ()"), word})),
            "CommandStream.commands[1].args.move.o: expected <x, y, z> of numbers, the zero vector 0 "
            "or a vector label without a frame, got the word 'edge'");

  auto symbol = wire_of("Slide (<0, 0.05, 0>)");
  symbol.args[0].scalars[1].symbol = "F_push";
  EXPECT_THAT(to_idl_error(stream_of({symbol})),
              HasSubstr("CommandStream.commands[0].args.slide.p: expected <x, y, z> of numbers, "
                        "the zero vector 0 or a vector label without a frame, got the vector "
                        "<0, 0.05*F_push, 0>"));

  auto shorthand = wire_of("Slide (0)");
  shorthand.args[0].scalars[0].coef = 0.5;
  EXPECT_THAT(to_idl_error(stream_of({shorthand})), HasSubstr("got the scalar 0.5"));

  auto feature = wire_of("Contact (edge, face)");
  feature.args[1].text = "corner";
  EXPECT_THAT(to_idl_error(stream_of({feature})),
              HasSubstr("commands[0].args.contact.feature2: expected one of vertex, edge, face, got the word 'corner'"));

  auto mode = wire_of("AssignMode (P, P, F, F, P, P)");
  mode.args[0].text = "P,P,F";
  EXPECT_THAT(to_idl_error(stream_of({mode})), HasSubstr("assign_mode.selection: expected six of P or F, got the list 'P,P,F'"));
}

TEST(ConvertCommandErrors, ArgumentCountsAndGroupsMustBeTheConstructs) {
  auto few = wire_of("Move (<0.1, 0, 0.2>, 0)");
  few.args.pop_back();
  EXPECT_EQ(to_idl_error(stream_of({few})), "CommandStream.commands[0].args: got 1 arguments, Move (p, o) takes 2");
  auto groups = wire_of("Pivot (edge, face; 0.04; <-0.3, 0, 0>)");
  groups.groups = {1, 2, 1};
  EXPECT_THAT(to_idl_error(stream_of({groups})),
              HasSubstr("CommandStream.commands[0].groups: got {1, 2, 1}, Pivot (<feature1>, <feature2>; <dim>; o) has {2, 1, 1}"));
  groups.groups.clear();  // empty groups mean one group: not Pivot's three
  EXPECT_THAT(to_idl_error(stream_of({groups})), HasSubstr("commands[0].groups: got {}, Pivot"));
  EXPECT_EQ(error_of([&] { to_idl(few); }),
            "args: got 1 arguments, Move (p, o) takes 2");  // relative to the command
  auto one_group = wire_of("Slide (<0, 0.05, 0>)");
  one_group.groups = {1};  // the explicit form of one group decodes as the empty one
  EXPECT_NO_THROW(to_idl(stream_of({one_group})));
}

TEST(ConvertCommandErrors, AZeroShorthandHoldingAnotherNumberIsRejected) {
  // Found by tests/fuzz/fuzz_idl: from_idl took it, and to_idl could not send it back.
  auto typed = to_idl(stream_of({wire_of("Move (<0.1, 0, 0.2>, 0)"), wire_of("GuardForce (<0, 0, F_contact>, 0)")}));
  auto bad = typed;
  bad.commands()[0].args().move().o().xyz({5e-307, 5e-307, 5e-307});
  EXPECT_THAT(from_idl_error(bad), HasSubstr("commands[0].args.move.o.xyz: VECTOR_ZERO holds 0 or -0"));
  bad = typed;
  bad.commands()[1].args().guard_force().tau().xyz()[0].symbol("F_push");
  EXPECT_THAT(from_idl_error(bad), HasSubstr("commands[1].args.guard_force.tau.xyz: VECTOR_ZERO holds the number 0"));
}

TEST(ConvertCommandErrors, UnknownEnumeratorsFromAnotherWriterAreRejectedNamingTheField) {
  auto typed = to_idl(stream_of({wire_of("Move (<0.1, 0, 0.2>, 0)"), wire_of("Contact (edge, face)"),
                                 wire_of("Force (<0, 0, -F_slide>, 0)")}));
  auto bad = typed;
  bad.commands()[0].args().move().p().form(static_cast<msg::VectorForm>(7));
  EXPECT_EQ(from_idl_error(bad), "CommandStream.commands[0].args.move.p.form: unknown value 7");
  bad = typed;
  bad.commands()[1].args().contact().feature2(static_cast<msg::FeatureType>(5));
  EXPECT_EQ(from_idl_error(bad), "CommandStream.commands[1].args.contact.feature2: unknown value 5");
  bad = typed;
  bad.commands()[2].args().force().tau().form(msg::VECTOR_LABEL);
  EXPECT_THAT(from_idl_error(bad), HasSubstr("commands[2].args.force.tau.form: VECTOR_LABEL"));
  bad = typed;
  bad.commands()[0].args()._d() = static_cast<msg::Op>(99);
  EXPECT_EQ(from_idl_error(bad), "CommandStream.commands[0].args: unknown construct 99");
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
  ws.ack_seq = 42;
  ws.grasped = "block";
  EXPECT_EQ(from_idl(to_idl(ws)).controller, transport::WorkcellState::Controller::kHolding);
  EXPECT_EQ(from_idl(to_idl(ws)).ack_seq, 42u);
  EXPECT_EQ(from_idl(to_idl(ws)).grasped, "block");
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

transport::Alert error_report_with(std::size_t objects) {
  transport::Alert a;
  a.header = {"workcell", 3, 12.5};
  a.code = "guard_not_met";
  a.stream_id = 4;
  a.seq = 27;
  a.X_WE = {{0.7, -0.15, 0.2}, {0, 1, 0, 0}};
  a.contact = {true, {0.71, -0.15, 0.095}, {-1, 0, 0}};
  a.environment = true;
  for (std::size_t i = 0; i < objects; ++i) {
    a.objects.push_back({"object" + std::to_string(i), {{0.1 * i, 0.2, 0.3}, {0, 0, 0, 1}}, true});
  }
  return a;
}

TEST(Convert, AnErrorReportKeepsItsContactAndEveryObjectThroughCdr) {
  const transport::Alert a = error_report_with(3);
  const transport::Alert back = from_idl(through_cdr<msg::AlertPubSubType>(to_idl(a)));
  EXPECT_EQ(back.seq, 27u);
  EXPECT_TRUE(back.contact.in_contact);
  EXPECT_EQ(back.contact.p_W, a.contact.p_W);
  EXPECT_EQ(back.contact.n_W, a.contact.n_W);
  EXPECT_TRUE(back.environment);
  ASSERT_EQ(back.objects.size(), 3u);
  EXPECT_EQ(back.objects[2].name, "object2");
  EXPECT_EQ(back.objects[2].X_WO.p_m, a.objects[2].X_WO.p_m);
  EXPECT_EQ(back.objects[2].X_WO.q_wxyz, a.objects[2].X_WO.q_wxyz);
  EXPECT_EQ(error_of([] { to_idl(error_report_with(transport::kMaxObjectsPerUpdate + 1)); }),
            "Alert.objects: 65 elements exceed the IDL bound of 64");
}

TEST(Convert, OversizedSequencesAndUnknownEnumsAreRejectedNamingTheField) {
  auto big = to_idl(every_construct_stream());
  big.commands().resize(transport::kMaxCommandsPerMessage + 1);
  EXPECT_EQ(from_idl_error(big), "CommandStream.commands: 129 elements exceed the IDL bound of 128");
  auto many = stream_of({});
  many.commands.resize(transport::kMaxCommandsPerMessage + 1, wire_of("Release ()"));
  EXPECT_EQ(to_idl_error(many), "CommandStream.commands: 129 elements exceed the IDL bound of 128");
  msg::CommandStreamFrame frame;
  frame.body().resize(transport::kMaxStreamBodyBytes + 1);
  EXPECT_EQ(error_of([&] { from_idl(frame); }),
            "CommandStreamFrame.body: 32769 elements exceed the IDL bound of 32768");
  auto status = to_idl(transport::CommandStatus{});
  status.state(9);
  EXPECT_EQ(error_of([&] { from_idl(status); }), "CommandStatus.state: unknown value 9");
}

TEST(LinkFrameSize, IsTheCdrSizeOfTheHeaderAndThePackedBody) {
  // CommandStreamFrame in CDR: encapsulation 4; Header: source (4 + 7 + 1 = 12, padded to 16),
  // seq 8, sent_s 8; body: length 4 + the packed bytes. The layout the packed CommandStream had
  // on DDS before commands were typed, so the uplink figures are unchanged.
  const auto s = every_construct_stream();
  const std::size_t body = transport::pack_stream_body(s).size();
  EXPECT_EQ(link_frame_size(transport::Message{s}), 4u + 16u + 8u + 8u + 4u + body);
  EXPECT_GE(transport::estimate_wire_size(transport::Message{s}), link_frame_size(transport::Message{s}));
}

TEST(LinkFrameSize, AMoveCostsAFewPackedBytesOnTheLinkAndItsIdlStructOnDds) {
  const auto move = wire_of("Move (<0.03988, 0.00293, -0.12421>, <-3e-05, 0.00059, -0.00251>)");
  const transport::Message one{stream_of({move})};
  const transport::Message two{stream_of({move, move})};
  const std::size_t on_link = link_frame_size(two) - link_frame_size(one);
  const std::size_t on_dds = serialized_size(two) - serialized_size(one);
  // Packed: op 1, counts 1, two argument heads 2, six short decimals of 1-3 bytes.
  EXPECT_LE(on_link, 4u + 18u);
  // Typed: seq 8, construct 4, two Vectors of form 4 + padding 4 + xyz 24 + label 5 (+ padding).
  EXPECT_GE(on_dds, 4 * on_link) << on_dds << " bytes on DDS, " << on_link << " on the link";
  RecordProperty("move_bytes_on_dds", static_cast<int>(on_dds));
  RecordProperty("move_bytes_on_link", static_cast<int>(on_link));
}

TEST(LinkFrameSize, EqualsTheCdrSizeForEveryOtherTopic) {
  transport::EnvironmentUpdate eu;
  eu.objects.push_back({"block", {{1, 2, 3}, {1, 0, 0, 0}}, true});
  const transport::Message update{eu};
  EXPECT_EQ(link_frame_size(update), serialized_size(update));
  EXPECT_GE(transport::estimate_wire_size(update), serialized_size(update));
  const transport::Message control{transport::OperatorControl{}};
  EXPECT_EQ(link_frame_size(control), serialized_size(control));
  // The error report grows by its objects, on the link as on DDS, and the estimate bounds it.
  const transport::Message bare{error_report_with(0)};
  const transport::Message report{error_report_with(3)};
  EXPECT_EQ(link_frame_size(report), serialized_size(report));
  EXPECT_GT(link_frame_size(report), link_frame_size(bare) + 3 * 7 * 8);
  EXPECT_GE(transport::estimate_wire_size(report), serialized_size(report));
  const auto delivered = transport::from_link_frame(transport::to_link_frame(report));
  EXPECT_EQ(std::get<transport::Alert>(delivered).objects.size(), 3u);
}

TEST(LinkFrameSize, AStreamBeyondTheCodecsBoundsIsRefusedNamingTheField) {
  auto s = stream_of({wire_of("Slide (<0, 0.05, 0>)")});
  s.commands[0].args[0].scalars.resize(transport::kMaxScalarsPerArg + 1);
  EXPECT_EQ(error_of([&] { link_frame_size(transport::Message{s}); }),
            "CommandStream.commands[0].args[0].scalars: 7 elements exceed the bound of 6");
}

}  // namespace
}  // namespace teleprog::dds
