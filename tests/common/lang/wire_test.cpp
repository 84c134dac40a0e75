// The IDL mapping: AST <-> transport::WireCommand / CommandStream is lossless, symbolic forces
// stay symbolic, and malformed wire commands are rejected with a reason, never a crash.
#include "common/lang/wire.h"

#include "common/transport/command_codec.h"

#include "common/lang/parser.h"
#include "common/lang/printer.h"
#include "tests/common/lang/lang_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace teleprog::lang {
namespace {

using ::testing::HasSubstr;
using transport::CommandArg;
using transport::WireCommand;

Command parsed(const std::string& text) {
  auto r = parse_command(text);
  EXPECT_TRUE(r.ok()) << text;
  return r.command;
}

WireCommand wire_of(const std::string& text) { return to_wire(parsed(text)); }

std::string decode_error(const WireCommand& w) {
  const auto d = from_wire(w);
  EXPECT_FALSE(d.ok()) << "accepted: " << (d.ok() ? print(*d.value) : "");
  return d.error;
}

TEST(Wire, CarriesTheSelectionAsOneListOfSixWords) {
  const auto w = wire_of("AssignMode (P, P, F, F, P, P)");
  EXPECT_EQ(w.op, "AssignMode");
  ASSERT_EQ(w.args.size(), 1u);
  EXPECT_EQ(w.args[0].kind, CommandArg::Kind::kList);
  EXPECT_EQ(w.args[0].text, "P,P,F,F,P,P");
  EXPECT_TRUE(w.groups.empty());
}

TEST(Wire, KeepsSymbolicForcesSymbolic) {
  const auto w = wire_of("Force (<0, 0, -F_slide>, 0)");
  ASSERT_EQ(w.args.size(), 2u);
  EXPECT_EQ(w.args[0].kind, CommandArg::Kind::kVector);
  ASSERT_EQ(w.args[0].scalars.size(), 3u);
  EXPECT_EQ(w.args[0].scalars[2].coef, -1.0);
  EXPECT_EQ(w.args[0].scalars[2].symbol, "F_slide");
  EXPECT_EQ(w.args[1].kind, CommandArg::Kind::kScalar);  // the zero shorthand stays a scalar
  const auto g = wire_of("GuardForce (0, <0.04*F_stick, 0, 0>)");
  EXPECT_EQ(g.args[1].scalars[0].coef, 0.04);
  EXPECT_EQ(g.args[1].scalars[0].symbol, "F_stick");
}

TEST(Wire, SendsGroupCountsOnlyForMultiGroupConstructs) {
  EXPECT_EQ(wire_of("Pivot (edge, face; 0.04; <-0.3, 0, 0>)").groups,
            (std::vector<std::uint32_t>{2, 1, 1}));
  EXPECT_EQ(wire_of("CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)").groups,
            (std::vector<std::uint32_t>{1, 1, 1, 2}));
  EXPECT_TRUE(wire_of("Slide (<0, 0.05, 0>)").groups.empty());
  EXPECT_TRUE(wire_of("Release ()").groups.empty());
}

TEST(Wire, CarriesLabelsWithTheirReferenceFramesAndWords) {
  const auto w = wire_of("CreateFrame (tf1:KB; cp1:WST; x1:KB; y1:KB, z1:KB)");
  EXPECT_EQ(w.args[1].kind, CommandArg::Kind::kLabel);
  EXPECT_EQ(w.args[1].text, "cp1");
  EXPECT_EQ(w.args[1].frame, "WST");
  const auto p = wire_of("Pivot (edge, face; 0.04; rot1)");
  EXPECT_EQ(p.args[0].kind, CommandArg::Kind::kWord);
  EXPECT_EQ(p.args[3].kind, CommandArg::Kind::kLabel);
  EXPECT_EQ(p.args[3].frame, "");
}

TEST(Wire, RoundTripsEverySeedFormThroughTextAstAndWire) {
  for (const char* form : {"AssignMode (P, P, F, F, P, P)", "Force (<0, 0, -F_slide>, 0)",
                           "Slide (<0, 0.05, 0>)", "GuardForce (0, <0.04*F_stick, 0, 0>)",
                           "Pivot (edge, face; 0.04; <-0.3, 0, 0>)",
                           "CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)", "Release ()",
                           "Insert (peg.tip, block.hole1; <0, 0, -1>; 0.03, 0.0001; F_push)"}) {
    const Command c = parsed(form);
    const auto back = from_wire(to_wire(c));
    ASSERT_TRUE(back.ok()) << form << ": " << back.error;
    EXPECT_TRUE(equivalent(c, *back.value)) << form;
    EXPECT_EQ(print(*back.value), form);
  }
}

TEST(Wire, RoundTripsRandomCommandsOfEveryConstructLosslessly) {
  std::mt19937_64 rng(99);
  for (int op = 0; op < kOpCount; ++op) {
    for (int k = 0; k < 300; ++k) {
      Command c = testing::random_command(rng, static_cast<Op>(op));
      c.seq = rng();
      const auto w = to_wire(c);
      const auto back = from_wire(w);
      ASSERT_TRUE(back.ok()) << print(c) << ": " << back.error;
      ASSERT_TRUE(equivalent(c, *back.value)) << print(c);
      // text <-> AST <-> wire agree: the decoded command prints to the same text.
      ASSERT_EQ(print(*back.value), print(c));
    }
  }
}

TEST(Wire, RoundTripsStreamsOfTheExamplePrograms) {
  const auto r = parse(testing::read_source_file("docs/examples/approach_and_insert.tp"));
  ASSERT_TRUE(r.ok());
  for (const auto& s : r.program.streams) {
    const auto w = to_wire(s);
    EXPECT_EQ(w.stream_id, s.id);
    EXPECT_EQ(w.first_seq, s.first_seq);
    EXPECT_TRUE(w.closes_stream);
    ASSERT_EQ(w.commands.size(), s.commands.size());
    EXPECT_EQ(w.commands.front().seq, s.first_seq);
    const auto back = from_wire(w);
    ASSERT_TRUE(back.ok()) << back.error;
    EXPECT_TRUE(equivalent(s, *back.value));
  }
}

TEST(Wire, ExampleProgramsSurviveThePackedEncodingOfTheIdlUnchanged) {
  const auto r = parse(testing::read_source_file("docs/examples/approach_and_insert.tp"));
  ASSERT_TRUE(r.ok());
  for (const auto& s : r.program.streams) {
    const auto unpacked = transport::unpack_stream_body(transport::pack_stream_body(to_wire(s)));
    ASSERT_TRUE(unpacked.stream) << unpacked.error;
    const auto back = from_wire(*unpacked.stream);
    ASSERT_TRUE(back.ok()) << back.error;
    EXPECT_TRUE(equivalent(s, *back.value));
  }
}

TEST(Wire, EveryConstructNameAndSymbolicForceIsAOneByteWordOfThePackedEncoding) {
  const auto& words = transport::codec_dictionary();
  auto known = [&](const std::string& w) { return std::find(words.begin(), words.end(), w) != words.end(); };
  for (int i = 0; i < kOpCount; ++i) EXPECT_TRUE(known(op_name(static_cast<Op>(i)))) << op_name(static_cast<Op>(i));
  for (const char* w : {"F_slide", "F_push", "F_contact", "F_stick", "KB", "WST", "vertex", "edge", "face"}) {
    EXPECT_TRUE(known(w)) << w;
  }
  EXPECT_LT(words.size(), 127u) << "dictionary codes must stay one varint byte";
}

TEST(WireErrors, RejectsAnUnknownOp) {
  WireCommand w;
  w.op = "Teleport";
  EXPECT_THAT(decode_error(w), HasSubstr("unknown op 'Teleport'"));
}

TEST(WireErrors, RejectsMagnitudesBeyondTheLimitsAsTheParserDoes) {
  auto w = wire_of("Move (<0, 0, 0.01>, 0)");
  w.args[0].scalars[2].coef = 1e308;
  EXPECT_THAT(decode_error(w), HasSubstr("Move: p element 3 is 1e+308, beyond the limit |x| <= 10 m"));
}

TEST(WireErrors, RejectsAnUnknownArgumentKind) {
  auto w = wire_of("Slide (<0, 0.05, 0>)");
  w.args[0].kind = static_cast<CommandArg::Kind>(9);
  EXPECT_THAT(decode_error(w), HasSubstr("unknown argument kind 9"));
}

TEST(WireErrors, RejectsNonFiniteNumbers) {
  auto w = wire_of("Slide (<0, 0.05, 0>)");
  w.args[0].scalars[1].coef = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(decode_error(w), HasSubstr("not a finite number"));
  w.args[0].scalars[1].coef = std::numeric_limits<double>::infinity();
  EXPECT_THAT(decode_error(w), HasSubstr("not a finite number"));
  auto t = wire_of("Force (<0, 0, -F_slide>, 0)");
  t.args[1].scalars[0].coef = -std::numeric_limits<double>::infinity();
  EXPECT_THAT(decode_error(t), HasSubstr("not a finite number"));
}

TEST(WireErrors, RejectsUnknownSymbolsAndSymbolsInNumericArguments) {
  auto w = wire_of("Force (<0, 0, -F_slide>, 0)");
  w.args[0].scalars[2].symbol = "F_magic";
  EXPECT_THAT(decode_error(w), HasSubstr("unknown symbolic force 'F_magic'"));
  auto s = wire_of("Slide (<0, 0.05, 0>)");
  s.args[0].scalars[1].symbol = "F_push";
  EXPECT_THAT(decode_error(s), HasSubstr("must be a number"));
}

TEST(WireErrors, RejectsLabelTextThatCouldNotBePrinted) {
  auto w = wire_of("AssignFrame (tf1)");
  w.args[0].text = "tf 1";
  EXPECT_THAT(decode_error(w), HasSubstr("AssignFrame: <name> must be"));
  w.args[0].text = "";
  EXPECT_THAT(decode_error(w), HasSubstr("AssignFrame: <name> must be"));
  auto c = wire_of("CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)");
  c.args[2].frame = "K)B";
  EXPECT_THAT(decode_error(c), HasSubstr("<x-axis>:<ref-fm> must be label:frame"));
}

TEST(WireErrors, RejectsFieldsTheArgumentsFormDoesNotUse) {
  auto w = wire_of("Slide (<0, 0.05, 0>)");
  w.args[0].text = "stray";
  EXPECT_THAT(decode_error(w), HasSubstr("Slide: p must be"));
}

TEST(WireErrors, RejectsGroupsThatDoNotMatchTheConstruct) {
  auto w = wire_of("Pivot (edge, face; 0.04; <-0.3, 0, 0>)");
  w.groups = {1, 2, 1};
  EXPECT_THAT(decode_error(w), HasSubstr("Pivot: group 1 takes 2 argument(s), got 1"));
  w.groups = {2, 1, 2};
  EXPECT_THAT(decode_error(w), HasSubstr("groups add up to 5 arguments but 4 are present"));
  w.groups.clear();
  EXPECT_THAT(decode_error(w), HasSubstr("expected 3 ';'-separated group(s), got 1"));
}

TEST(WireErrors, RejectsABadSelectionList) {
  auto w = wire_of("AssignMode (P, P, F, F, P, P)");
  w.args[0].text = "P,P,F";
  EXPECT_THAT(decode_error(w), HasSubstr("exactly 6 entries"));
  w.args[0].text = "P,P,F,F,P,Q";
  EXPECT_THAT(decode_error(w), HasSubstr("entry 6 must be P (position) or F (force), got 'Q'"));
  w.args[0].text = "";
  EXPECT_THAT(decode_error(w), HasSubstr("exactly 6 entries of P or F, got 0"));
}

TEST(WireErrors, RejectsWhatExceedsTheIdlBounds) {
  auto w = wire_of("Slide (<0, 0.05, 0>)");
  w.args[0].scalars.resize(kWireMaxScalars + 1);
  EXPECT_THAT(decode_error(w), HasSubstr("7 scalars (IDL bound 6)"));
  WireCommand many;
  many.op = "Release";
  many.args.resize(kWireMaxArgs + 1);
  EXPECT_THAT(decode_error(many), HasSubstr("exceed the IDL bounds"));
}

TEST(WireErrors, RejectsAStreamWhoseSeqNumbersDoNotFollowFirstSeq) {
  const auto r = parse("Stream 3 seq 17 {\n  Release ()\n  Release ()\n}\n");
  ASSERT_TRUE(r.ok());
  auto w = to_wire(r.program.streams[0]);
  w.commands[1].seq = 19;
  const auto d = from_wire(w);
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.error, HasSubstr("stream 3: command 2 has seq 19, expected 18"));
  w.commands[1].seq = 18;
  w.commands[1].op = "Nope";
  EXPECT_THAT(from_wire(w).error, HasSubstr("stream 3, seq 18: unknown op 'Nope'"));
}

TEST(WireErrors, SurvivesRandomlyCorruptedWireCommands) {
  std::mt19937_64 rng(4242);
  int rejected = 0;
  for (int i = 0; i < 20000; ++i) {
    WireCommand w = to_wire(testing::random_command(rng));
    // Corrupt one field at random.
    switch (rng() % 8) {
      case 0: if (!w.args.empty()) w.args[rng() % w.args.size()].kind = static_cast<CommandArg::Kind>(rng() % 7); break;
      case 1: if (!w.args.empty()) w.args.erase(w.args.begin() + static_cast<long>(rng() % w.args.size())); break;
      case 2: w.groups.push_back(static_cast<std::uint32_t>(rng() % 4)); break;
      case 3: if (!w.args.empty()) w.args[rng() % w.args.size()].scalars.push_back({std::numeric_limits<double>::quiet_NaN(), ""}); break;
      case 4: if (!w.args.empty()) w.args[rng() % w.args.size()].text += static_cast<char>(rng() % 256); break;
      case 5: w.op = testing::random_identifier(rng); break;
      case 6: if (!w.args.empty()) w.args[rng() % w.args.size()].frame = testing::random_identifier(rng); break;
      default: w.args.push_back(w.args.empty() ? CommandArg{} : w.args[0]); break;
    }
    const auto d = from_wire(w);
    if (!d.ok()) {
      ++rejected;
      ASSERT_FALSE(d.error.empty());
    } else {
      // Whatever is accepted must survive the round trip through text.
      const auto text = print(*d.value);
      const auto r = parse_command(text);
      ASSERT_TRUE(r.ok()) << text;
      ASSERT_TRUE(equivalent(*d.value, r.command)) << text;
    }
  }
  EXPECT_GT(rejected, 10000);  // most corruptions must be caught (some are harmless, e.g. a frame on a framed label)
}

}  // namespace
}  // namespace teleprog::lang
