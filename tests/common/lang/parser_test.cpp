// Grammar conformance: every construct of Appendix B in the seed's own forms (with numbers),
// stream blocks, comments, and every syntax error with its position.
#include "common/lang/parser.h"

#include "common/lang/signature.h"
#include "tests/common/lang/lang_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace teleprog::lang {
namespace {

using ::testing::HasSubstr;

Command parse_ok(const std::string& text) {
  auto r = parse_command(text);
  EXPECT_TRUE(r.ok()) << text << "\n" << (r.diagnostics.empty() ? "" : format(r.diagnostics[0]));
  return r.command;
}

// The single diagnostic of a text that must fail.
Diagnostic parse_error(const std::string& text) {
  auto r = parse(text, "t.tp");
  EXPECT_FALSE(r.ok()) << text;
  if (r.diagnostics.empty()) return {};
  return r.diagnostics.front();
}

void expect_scalar(const Scalar& s, double coef, const std::string& symbol) {
  EXPECT_EQ(s.coef, coef);  // parsed decimal literals: exact equality with the same literal
  EXPECT_EQ(s.symbol, symbol);
}

TEST(Parser, AcceptsTheSeedsAssignModeAsOneSelectionList) {
  const auto c = parse_ok("AssignMode (P, P, F, F, P, P)");
  EXPECT_EQ(c.op, Op::kAssignMode);
  ASSERT_EQ(c.args.size(), 1u);
  EXPECT_EQ(c.args[0].form, Arg::Form::kList);
  EXPECT_EQ(c.args[0].words, (std::vector<std::string>{"P", "P", "F", "F", "P", "P"}));
}

TEST(Parser, AcceptsTheSeedsForceWithASymbolicSlideForceAndTheZeroShorthand) {
  const auto c = parse_ok("Force (<0, 0, -F_slide>, 0)");
  ASSERT_EQ(c.args.size(), 2u);
  EXPECT_EQ(c.args[0].form, Arg::Form::kVector);
  ASSERT_EQ(c.args[0].scalars.size(), 3u);
  expect_scalar(c.args[0].scalars[0], 0.0, "");
  expect_scalar(c.args[0].scalars[2], -1.0, "F_slide");
  EXPECT_EQ(c.args[1].form, Arg::Form::kScalar);
  expect_scalar(c.args[1].scalars[0], 0.0, "");
}

TEST(Parser, AcceptsTheSeedsSlide) {
  const auto c = parse_ok("Slide (<0, 0.05, 0>)");
  EXPECT_EQ(c.op, Op::kSlide);
  expect_scalar(c.args[0].scalars[1], 0.05, "");
  EXPECT_EQ(c.groups, (std::vector<std::uint32_t>{1}));
}

TEST(Parser, AcceptsTheSeedsGuardForceWithAScaledSymbolicTorque) {
  const auto c = parse_ok("GuardForce (0, <0.04*F_stick, 0, 0>)");
  EXPECT_EQ(c.args[0].form, Arg::Form::kScalar);
  expect_scalar(c.args[1].scalars[0], 0.04, "F_stick");
}

TEST(Parser, AcceptsTheSeedsPivotWithThreeGroups) {
  const auto c = parse_ok("Pivot (edge, face; 0.04; <-0.3, 0, 0>)");
  EXPECT_EQ(c.groups, (std::vector<std::uint32_t>{2, 1, 1}));
  EXPECT_EQ(c.args[0].form, Arg::Form::kWord);
  EXPECT_EQ(c.args[0].text, "edge");
  EXPECT_EQ(c.args[1].text, "face");
  expect_scalar(c.args[2].scalars[0], 0.04, "");
  expect_scalar(c.args[3].scalars[0], -0.3, "");
}

TEST(Parser, AcceptsTheSeedsCreateFrameWithACommaBetweenYAndZ) {
  const auto c = parse_ok("CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)");
  EXPECT_EQ(c.groups, (std::vector<std::uint32_t>{1, 1, 1, 2}));
  ASSERT_EQ(c.args.size(), 5u);
  EXPECT_EQ(c.args[0].text, "tf1");
  EXPECT_EQ(c.args[0].frame, "KB");
  EXPECT_EQ(c.args[4].text, "z1");
  EXPECT_EQ(c.args[4].frame, "KB");
}

TEST(Parser, AcceptsCreateFrameSplitOverTwoLinesAsInAppendixB1) {
  const auto c = parse_ok("CreateFrame (tf1:KB; cp1:WST;\n    x1:KB; y1:KB, z1:KB)");
  EXPECT_EQ(c.args[1].frame, "WST");
}

TEST(Parser, AcceptsEveryRemainingConstructOfAppendixB) {
  EXPECT_EQ(parse_ok("LabelVector (v1, <1, 0, 0>)").args[0].text, "v1");
  EXPECT_EQ(parse_ok("LabelNormal (n1)").op, Op::kLabelNormal);
  EXPECT_EQ(parse_ok("LabelContactPt (cp1)").op, Op::kLabelContactPt);
  EXPECT_EQ(parse_ok("TrackContactPt (cp2)").op, Op::kTrackContactPt);
  EXPECT_EQ(parse_ok("AssignFrame (tf1)").args[0].text, "tf1");
  EXPECT_EQ(parse_ok("Velocity (<0.01, 0, 0>, 0)").op, Op::kVelocity);
  expect_scalar(parse_ok("Time (2.5)").args[0].scalars[0], 2.5, "");
  EXPECT_EQ(parse_ok("GuardPosition (<0, 0, 0.004>, 0)").op, Op::kGuardPosition);
  EXPECT_EQ(parse_ok("GuardAcceleration (<0, 0, 2>, 0)").op, Op::kGuardAcceleration);
  EXPECT_EQ(parse_ok("Move (<0.1, 0, 0.2>, <0, 0, 0.5>)").op, Op::kMove);
  const auto grasp = parse_ok("Grasp (peg.side1, peg.side2)");
  EXPECT_EQ(grasp.args[0].form, Arg::Form::kLabel);
  EXPECT_EQ(grasp.args[1].text, "peg.side2");
  const auto release = parse_ok("Release ()");
  EXPECT_TRUE(release.args.empty());
  EXPECT_EQ(release.groups, (std::vector<std::uint32_t>{0}));
}

TEST(Parser, AcceptsTheExtensionsForContactToleranceAndInsert) {
  EXPECT_EQ(parse_ok("Contact (vertex, face)").args[0].text, "vertex");
  EXPECT_TRUE(parse_ok("FreeSpace ()").args.empty());
  const auto tol = parse_ok("Tolerance (0.002, 0.02; 0.005, 0.05)");
  EXPECT_EQ(tol.groups, (std::vector<std::uint32_t>{2, 2}));
  const auto ins = parse_ok("Insert (peg.tip, block.hole1; <0, 0, -1>; 0.03, 0.0001; F_push)");
  EXPECT_EQ(ins.groups, (std::vector<std::uint32_t>{2, 1, 2, 1}));
  expect_scalar(ins.args[5].scalars[0], 1.0, "F_push");
  expect_scalar(ins.args[4].scalars[0], 0.0001, "");
}

TEST(Parser, AcceptsAVectorLabelWhereAVectorIsExpected) {
  const auto c = parse_ok("Pivot (edge, face; 0.04; rot1)");
  EXPECT_EQ(c.args[3].form, Arg::Form::kLabel);
  EXPECT_EQ(c.args[3].text, "rot1");
}

TEST(Parser, AcceptsExponentsAndLeadingDots) {
  const auto c = parse_ok("Slide (<1e-3, .5, -2.5E-1>)");
  expect_scalar(c.args[0].scalars[0], 1e-3, "");
  expect_scalar(c.args[0].scalars[1], 0.5, "");
  expect_scalar(c.args[0].scalars[2], -0.25, "");
}

TEST(Parser, AcceptsTheSeedsSection83SequenceWrittenOnOneLine) {
  const auto r = parse("AssignMode (P, P, F, F, P, P) Force (<0, 0, -F_slide>, 0) Slide (<0, 0.05, 0>)");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.program.streams.size(), 1u);
  EXPECT_TRUE(r.program.streams[0].implicit);
  ASSERT_EQ(r.program.streams[0].commands.size(), 3u);
  EXPECT_EQ(r.program.streams[0].commands[2].op, Op::kSlide);
}

TEST(Parser, NumbersCommandsOfAProgramWithoutStreamsFromOne) {
  const auto r = parse("Release ()\nRelease ()\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.program.streams[0].id, 1u);
  EXPECT_EQ(r.program.streams[0].commands[0].seq, 1u);
  EXPECT_EQ(r.program.streams[0].commands[1].seq, 2u);
}

TEST(Parser, GivesCommandsOfAStreamConsecutiveSeqNumbersFromItsHeader) {
  const auto r = parse("Stream 3 seq 17 {\n  Release ()\n  FreeSpace ()\n}\n");
  ASSERT_TRUE(r.ok());
  const auto& s = r.program.streams.at(0);
  EXPECT_FALSE(s.implicit);
  EXPECT_EQ(s.id, 3u);
  EXPECT_EQ(s.first_seq, 17u);
  EXPECT_EQ(s.commands.at(0).seq, 17u);
  EXPECT_EQ(s.commands.at(1).seq, 18u);
  EXPECT_EQ(s.pos.line, 1);
  EXPECT_EQ(s.end_pos.line, 4);
}

TEST(Parser, RecordsPositionsOfCommandsAndArguments) {
  const auto r = parse("\n  Slide (<0, 0.05, 0>)\n");
  ASSERT_TRUE(r.ok());
  const auto& c = r.program.streams[0].commands[0];
  EXPECT_EQ(c.pos.line, 2);
  EXPECT_EQ(c.pos.col, 3);
  EXPECT_EQ(c.args[0].pos.col, 10);
}

TEST(Parser, KeepsLeadingAndTrailingComments) {
  const auto r = parse("# first\nRelease ()  # why\n# last\n");
  ASSERT_TRUE(r.ok());
  const auto& c = r.program.streams[0].commands[0];
  EXPECT_EQ(c.comments_before, (std::vector<std::string>{" first"}));
  EXPECT_TRUE(c.has_trailing_comment);
  EXPECT_EQ(c.trailing_comment, " why");
  EXPECT_EQ(r.program.trailing_comments, (std::vector<std::string>{" last"}));
}

TEST(Parser, KeepsCommentsWrittenInsideAMultiLineCommandAboveIt) {
  const auto r = parse("CreateFrame (tf1:KB; cp1:KB;  # origin\n    x1:KB; y1:KB, z1:KB)  # frame\n");
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.at(0));
  const auto& c = r.program.streams.at(0).commands.at(0);
  EXPECT_EQ(c.comments_before, (std::vector<std::string>{" origin"}));
  EXPECT_EQ(c.trailing_comment, " frame");
}

TEST(Parser, ParsesTheExampleProgramsWithoutErrors) {
  for (const char* file : {"docs/examples/slide_and_pivot.tp", "docs/examples/approach_and_insert.tp"}) {
    const auto text = testing::read_source_file(file);
    ASSERT_FALSE(text.empty()) << file;
    const auto r = parse(text, file);
    EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : format(r.diagnostics[0]));
  }
}

// --- syntax errors: each reported with its position -------------------------------------------

TEST(ParserErrors, NamesAnUnknownCommandAndSuggestsTheClosestConstruct) {
  const auto d = parse_error("Slid (<0, 1, 0>)");
  EXPECT_EQ(d.pos.line, 1);
  EXPECT_EQ(d.pos.col, 1);
  EXPECT_THAT(d.message, HasSubstr("unknown command 'Slid'"));
  EXPECT_THAT(d.message, HasSubstr("did you mean 'Slide'"));
  EXPECT_EQ(format(d), "t.tp:1:1: " + d.message);
}

TEST(ParserErrors, RejectsAMissingClosingParenthesisAtTheNextToken) {
  const auto r = parse("Slide (<0, 1, 0>\nRelease ()\n", "t.tp");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].pos.line, 2);
  EXPECT_EQ(r.diagnostics[0].pos.col, 1);
  EXPECT_THAT(r.diagnostics[0].message, HasSubstr("expected ',', ';' or ')'"));
  // Recovery: the next line still parses.
  ASSERT_EQ(r.program.streams.size(), 1u);
  EXPECT_EQ(r.program.streams[0].commands.at(0).op, Op::kRelease);
}

TEST(ParserErrors, RejectsAWrongNumberOfGroupsAndShowsTheForm) {
  const auto d = parse_error("Pivot (edge, face, 0.04, <-0.3, 0, 0>)");
  EXPECT_EQ(d.pos.col, 1);
  EXPECT_THAT(d.message, HasSubstr("expected 3 ';'-separated group(s), got 1"));
  EXPECT_THAT(d.message, HasSubstr("Pivot (<feature1>, <feature2>; <dim>; o)"));
}

TEST(ParserErrors, RejectsASemicolonBetweenTheYAndZAxesOfCreateFrame) {
  const auto d = parse_error("CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB; z1:KB)");
  EXPECT_THAT(d.message, HasSubstr("expected 4 ';'-separated group(s), got 5"));
}

TEST(ParserErrors, RejectsAWrongArgumentCountInAGroup) {
  const auto d = parse_error("Force (<0, 0, -F_slide>)");
  EXPECT_EQ(d.pos.col, 8);
  EXPECT_THAT(d.message, HasSubstr("Force: takes 2 argument(s), got 1"));
}

TEST(ParserErrors, RejectsAnAssignModeEntryOtherThanPOrF) {
  const auto d = parse_error("AssignMode (P, P, X, F, P, P)");
  EXPECT_THAT(d.message, HasSubstr("entry 3 must be P (position) or F (force), got 'X'"));
  EXPECT_THAT(parse_error("AssignMode (P, P, F)").message, HasSubstr("exactly 6 entries"));
}

TEST(ParserErrors, RejectsASymbolWhereANumberIsRequired) {
  const auto d = parse_error("Slide (<0, d, 0>)");
  EXPECT_EQ(d.pos.col, 8);
  EXPECT_THAT(d.message, HasSubstr("Slide: p element 2 must be a number; the symbol 'd'"));
  EXPECT_THAT(parse_error("Time (F_slide)").message, HasSubstr("Time: t must be a number"));
}

TEST(ParserErrors, RejectsAnUnknownSymbolicForceAndListsTheKnownOnes) {
  const auto d = parse_error("Force (<0, 0, -F_slip>, 0)");
  EXPECT_THAT(d.message, HasSubstr("unknown symbolic force 'F_slip'"));
  EXPECT_THAT(d.message, HasSubstr("F_slide, F_push, F_contact, F_stick"));
}

TEST(ParserErrors, RejectsANonZeroScalarWhereAVectorIsRequired) {
  const auto d = parse_error("Force (<0, 0, -F_slide>, 5)");
  EXPECT_EQ(d.pos.col, 26);
  EXPECT_THAT(d.message, HasSubstr("Force: tau must be a vector"));
  EXPECT_THAT(d.message, HasSubstr("accepted only as 0"));
}

TEST(ParserErrors, RejectsAVectorWithTwoElements) {
  EXPECT_THAT(parse_error("Slide (<0, 1>)").message, HasSubstr("must have 3 elements <x, y, z>, got 2"));
  EXPECT_THAT(parse_error("Slide (<>)").message, HasSubstr("empty vector"));
}

TEST(ParserErrors, RejectsALabelWithoutItsReferenceFrameInCreateFrame) {
  const auto d = parse_error("CreateFrame (tf1; cp1:KB; x1:KB; y1:KB, z1:KB)");
  EXPECT_EQ(d.pos.col, 14);
  EXPECT_THAT(d.message, HasSubstr("needs a reference frame"));
}

TEST(ParserErrors, RejectsAReferenceFrameOnALabelThatTakesNone) {
  EXPECT_THAT(parse_error("LabelNormal (n1:KB)").message, HasSubstr("takes no reference frame"));
  EXPECT_THAT(parse_error("Slide (v1:KB)").message, HasSubstr("with a reference frame"));
}

TEST(ParserErrors, RejectsAFeatureTypeOutsideVertexEdgeFace) {
  const auto d = parse_error("Pivot (edge, corner; 0.04; <-0.3, 0, 0>)");
  EXPECT_EQ(d.pos.col, 14);
  EXPECT_THAT(d.message, HasSubstr("must be one of vertex, edge, face (got 'corner')"));
}

TEST(ParserErrors, RejectsTheSeedsGreekSymbolsWithTheirPosition) {
  const auto d = parse_error("Pivot (edge, face; 0.04; <-θ, 0, 0>)");
  EXPECT_EQ(d.pos.line, 1);
  EXPECT_EQ(d.pos.col, 28);  // columns count code points, so θ is one column
  EXPECT_THAT(d.message, HasSubstr("unexpected character 'θ'"));
}

TEST(ParserErrors, RejectsMagnitudesBeyondTheLimitOfTheirQuantity) {
  EXPECT_THAT(parse_error("Move (<0, 0, 1e308>, 0)").message,
              HasSubstr("Move: p element 3 is 1e+308, beyond the limit |x| <= 10 m"));
  EXPECT_THAT(parse_error("Move (0, <0, 0, 7>)").message, HasSubstr("Move: o element 3 is 7, beyond the limit |x| <= 6.28319 rad"));
  EXPECT_THAT(parse_error("Time (3601)").message, HasSubstr("Time: t is 3601, beyond the limit |x| <= 3600 s"));
  EXPECT_THAT(parse_error("Force (<0, 0, -2e4*F_slide>, 0)").message, HasSubstr("beyond the limit |x| <= 10000 N"));
  EXPECT_THAT(parse_error("GuardForce (0, <0, 1001, 0>)").message, HasSubstr("tau element 2 is 1001"));
  EXPECT_THAT(parse_error("Velocity (<11, 0, 0>, 0)").message, HasSubstr("beyond the limit |x| <= 10 m/s"));
  EXPECT_THAT(parse_error("Insert (a, b; <0, 0, -1001>; 0.03, 0.0001; F_push)").message,
              HasSubstr("axis element 3 is -1001, beyond the limit |x| <= 1000 (docs"));
  // At the limit is accepted.
  EXPECT_TRUE(parse("Move (<0, 0, -10>, <0, 0, 6.283185307179586>)").ok());
}

TEST(ParserErrors, RejectsNumbersThatAreNotFiniteDoubles) {
  EXPECT_THAT(parse_error("Time (1e999)").message, HasSubstr("out of range"));
  EXPECT_THAT(parse_error("Time (3abc)").message, HasSubstr("malformed number '3abc'"));
  EXPECT_THAT(parse_error("Time (inf)").message, HasSubstr("must be a number"));
  EXPECT_THAT(parse_error("Time (nan)").message, HasSubstr("must be a number"));
}

TEST(ParserErrors, RejectsAnUnclosedStreamAtItsHeader) {
  const auto d = parse_error("Stream 1 seq 1 {\n  Release ()\n");
  EXPECT_EQ(d.pos.line, 1);
  EXPECT_THAT(d.message, HasSubstr("Stream 1 is not closed with '}'"));
}

TEST(ParserErrors, RejectsNestedStreams) {
  const auto d = parse_error("Stream 1 seq 1 {\nStream 2 seq 1 {\n}\n");
  EXPECT_EQ(d.pos.line, 2);
  EXPECT_THAT(d.message, HasSubstr("do not nest"));
}

TEST(ParserErrors, RejectsAClosingBraceWithoutAStream) {
  const auto d = parse_error("Release ()\n}\n");
  EXPECT_EQ(d.pos.line, 2);
  EXPECT_THAT(d.message, HasSubstr("without an open Stream"));
}

TEST(ParserErrors, RejectsACommandOutsideStreamsWhenTheProgramHasStreams) {
  const auto d = parse_error("Stream 1 seq 1 {\n}\nRelease ()\n");
  EXPECT_EQ(d.pos.line, 3);
  EXPECT_THAT(d.message, HasSubstr("outside a Stream block"));
}

TEST(ParserErrors, RejectsMalformedStreamHeaders) {
  EXPECT_THAT(parse_error("Stream x seq 1 {\n}").message, HasSubstr("expected the stream number"));
  EXPECT_THAT(parse_error("Stream 1 1 {\n}").message, HasSubstr("expected 'seq'"));
  EXPECT_THAT(parse_error("Stream 1 seq 1.5 {\n}").message, HasSubstr("non-negative integer"));
  EXPECT_THAT(parse_error("Stream 1 seq 99999999999999999999 {\n}").message,
              HasSubstr("fits 64 bits"));
  EXPECT_THAT(parse_error("Stream 1 seq 1\n}").message, HasSubstr("expected '{'"));
}

TEST(ParserErrors, ReportsEveryErrorOfAProgramInSourceOrder) {
  const auto r = parse("Slid ()\nRelease ()\nTime (x)\nForce (1, 2, 3)\n", "t.tp");
  ASSERT_EQ(r.diagnostics.size(), 3u);
  EXPECT_EQ(r.diagnostics[0].pos.line, 1);
  EXPECT_EQ(r.diagnostics[1].pos.line, 3);
  EXPECT_EQ(r.diagnostics[2].pos.line, 4);
  EXPECT_EQ(r.program.streams.at(0).commands.size(), 1u);  // only Release parsed
}

TEST(ParserErrors, StopsAfterAHundredDiagnostics) {
  std::string text;
  for (int i = 0; i < 500; ++i) text += "@\n";
  const auto r = parse(text);
  ASSERT_EQ(r.diagnostics.size(), kMaxDiagnostics);
  EXPECT_EQ(r.diagnostics.back().message, "too many errors; stopping");
}

TEST(ParserErrors, ParseCommandRejectsTrailingText) {
  const auto r = parse_command("Release () Release ()");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics[0].pos.col, 12);
}

}  // namespace
}  // namespace teleprog::lang
