// Semantic validation (App. B.2-B.3): each semantic error, with the construct and what is
// missing, at the right position; and the seed's worked examples as valid programs.
#include "common/lang/validator.h"

#include "common/lang/parser.h"
#include "tests/common/lang/lang_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace teleprog::lang {
namespace {

using ::testing::HasSubstr;

std::vector<Diagnostic> check(const std::string& text) {
  const auto r = parse(text, "t.tp");
  EXPECT_TRUE(r.ok()) << text << "\n" << (r.diagnostics.empty() ? "" : format(r.diagnostics[0]));
  return validate(r.program);
}

std::string all(const std::vector<Diagnostic>& d) {
  std::string out;
  for (const auto& x : d) out += format(x) + "\n";
  return out;
}

// Exactly one problem, returned.
Diagnostic one(const std::string& text) {
  const auto d = check(text);
  EXPECT_EQ(d.size(), 1u) << text << "\n" << all(d);
  return d.empty() ? Diagnostic{} : d.front();
}

const char* kSlideSetup = "Contact (edge, face)\nAssignMode (P, P, F, F, P, P)\n";

TEST(Validator, AcceptsTheSeedsWorkedExamples) {
  const auto text = testing::read_source_file("docs/examples/slide_and_pivot.tp");
  const auto d = check(text);
  EXPECT_TRUE(d.empty()) << all(d);
}

TEST(Validator, AcceptsTheLongerExampleUsingEveryConstruct) {
  const auto d = check(testing::read_source_file("docs/examples/approach_and_insert.tp"));
  EXPECT_TRUE(d.empty()) << all(d);
}

// --- Slide (B.3): contact, a force-controlled axis and a preload along it ---------------------

TEST(Validator, RejectsASlideWithoutContact) {
  const auto d = one("AssignMode (P, P, F, F, P, P)\nForce (<0, 0, -F_slide>, 0)\nSlide (<0, 0.05, 0>)");
  EXPECT_EQ(d.pos.line, 3);
  EXPECT_EQ(d.pos.col, 1);
  EXPECT_THAT(d.message, HasSubstr("Slide: the slave must be in contact"));
}

TEST(Validator, RejectsASlideWithoutAForceControlledAxis) {
  const auto d = one("Contact (edge, face)\nAssignMode (P, P, P, P, P, P)\nSlide (<0, 0.05, 0>)");
  EXPECT_THAT(d.message, HasSubstr("Slide: needs at least one force-controlled axis"));
  EXPECT_THAT(d.message, HasSubstr("AssignMode at 2:1 selects P on all six axes"));
  EXPECT_THAT(one("Contact (edge, face)\nSlide (<0, 0.05, 0>)").message,
              HasSubstr("no AssignMode was given"));
}

TEST(Validator, RejectsASlideWithoutAPreload) {
  const auto d = one(std::string(kSlideSetup) + "Slide (<0, 0.05, 0>)");
  EXPECT_EQ(d.pos.line, 3);
  EXPECT_THAT(d.message, HasSubstr("Slide: needs a force preload along a force-controlled axis "
                                   "(f_z, tau_x)"));
  EXPECT_THAT(d.message, HasSubstr("no Force follows AssignMode at 2:1"));
}

TEST(Validator, RejectsASlideWhosePreloadIsOnlyOnPositionAxes) {
  const auto d = one(std::string(kSlideSetup) + "Force (<F_push, 0, 0>, 0)\nSlide (<0, 0.05, 0>)");
  EXPECT_THAT(d.message, HasSubstr("Force at 3:1 gives 0 there"));
}

TEST(Validator, ForgetsThePreloadWhenTheModeIsReassigned) {
  const auto d = one(std::string(kSlideSetup) +
                     "Force (<0, 0, -F_slide>, 0)\nAssignMode (P, P, F, F, P, P)\nSlide (<0, 0.05, 0>)");
  EXPECT_THAT(d.message, HasSubstr("AssignMode resets the preload to 0"));
}

TEST(Validator, ReportsEveryMissingConditionOfASlideAtOnce) {
  const auto d = check("Slide (<0, 0.05, 0>)");
  ASSERT_EQ(d.size(), 2u) << all(d);  // no contact, no force axis (so no preload to look for)
  EXPECT_THAT(d[0].message, HasSubstr("must be in contact"));
  EXPECT_THAT(d[1].message, HasSubstr("force-controlled axis"));
}

TEST(Validator, RejectsADisplacementAlongAForceControlledAxis) {
  const auto d = one(std::string(kSlideSetup) + "Force (<0, 0, -F_slide>, 0)\nSlide (<0, 0.05, 0.01>)");
  EXPECT_EQ(d.pos.col, 8);
  EXPECT_THAT(d.message, HasSubstr("Slide: p_z = 0.01 moves along z, which AssignMode at 2:1 "
                                   "makes force controlled"));
}

// --- guards (B.2): filtered through the selection matrix --------------------------------------

TEST(Validator, RejectsAForceGuardOnAForceControlledAxis) {
  const auto d = one(std::string(kSlideSetup) +
                     "Force (<0, 0, -F_slide>, 0)\nGuardForce (<0, 0, F_contact>, 0)\nSlide (<0, 0.05, 0>)");
  EXPECT_EQ(d.pos.line, 4);  // reported at the guard
  EXPECT_THAT(d.message, HasSubstr("GuardForce: component f_z is on a force-controlled axis"));
  EXPECT_THAT(d.message, HasSubstr("filter it out of Slide at 5:1"));
}

TEST(Validator, RejectsAPositionOrAccelerationGuardOnAPositionControlledAxis) {
  const std::string base = std::string(kSlideSetup) + "Force (<0, 0, -F_slide>, 0)\n";
  EXPECT_THAT(one(base + "GuardPosition (<0.01, 0, 0>, 0)\nSlide (<0, 0.05, 0>)").message,
              HasSubstr("GuardPosition: component p_x is on a position-controlled axis"));
  EXPECT_THAT(one(base + "GuardAcceleration (0, <0, 0, 1>)\nSlide (<0, 0.05, 0>)").message,
              HasSubstr("GuardAcceleration: component alpha_z is on a position-controlled axis"));
}

TEST(Validator, FiltersGuardsWithTheModeInEffectAtTheMotion) {
  // The guard is written under an all-P mode but the motion runs under the seed's pivot mode.
  const auto d = check("Contact (vertex, face)\nGuardForce (<0, 0, 1>, 0)\n"
                       "AssignMode (P, P, F, P, P, P)\nForce (<0, 0, -F_stick>, 0)\n"
                       "Pivot (edge, face; 0.04; <-0.3, 0, 0>)");
  ASSERT_EQ(d.size(), 1u) << all(d);
  EXPECT_EQ(d[0].pos.line, 2);
}

TEST(Validator, GuardAxesFollowTheInverseSelection) {
  const Selection s{Axis::kPosition, Axis::kPosition, Axis::kForce,
                    Axis::kPosition, Axis::kPosition, Axis::kPosition};
  EXPECT_EQ(guard_axes(Op::kGuardForce, s), (std::array<bool, 6>{true, true, false, true, true, true}));
  EXPECT_EQ(guard_axes(Op::kGuardPosition, s),
            (std::array<bool, 6>{false, false, true, false, false, false}));
  EXPECT_EQ(guard_axes(Op::kGuardAcceleration, s), guard_axes(Op::kGuardPosition, s));
  EXPECT_THROW(guard_axes(Op::kSlide, s), std::invalid_argument);
}

TEST(Validator, RejectsAGuardThatGuardsNothing) {
  const auto d = one("GuardForce (0, 0)\nMove (<0, 0, -0.05>, 0)");
  EXPECT_EQ(d.pos.line, 1);
  EXPECT_THAT(d.message, HasSubstr("GuardForce: every component is 0"));
}

TEST(Validator, RejectsAGuardOrTimeWithoutAFollowingMotionInItsStream) {
  const auto d = check("Stream 1 seq 1 {\n  GuardForce (<0, 0, 1>, 0)\n  Time (1)\n}\n"
                       "Stream 2 seq 3 {\n  Move (<0, 0, -0.05>, 0)\n}\n");
  ASSERT_EQ(d.size(), 2u) << all(d);
  EXPECT_EQ(d[0].pos.line, 2);
  EXPECT_THAT(d[0].message, HasSubstr("GuardForce is not followed by a Move, Slide or Pivot in stream 1"));
  EXPECT_EQ(d[1].pos.line, 3);
  EXPECT_THAT(d[1].message, HasSubstr("Time is not followed by a motion command"));
}

TEST(Validator, LetsAForceGuardedMoveEstablishTheContactForASlide) {
  const auto d = check("GuardForce (<0, 0, F_contact>, 0)\nMove (<0, 0, -0.05>, 0)\n"
                       "AssignMode (P, P, F, P, P, P)\nForce (<0, 0, -F_slide>, 0)\nSlide (<0.02, 0, 0>)");
  EXPECT_TRUE(d.empty()) << all(d);
}

TEST(Validator, TreatsAnUnguardedMoveAsLeavingContact) {
  const auto d = one("Contact (face, face)\nMove (<0, 0, 0.05>, 0)\nAssignMode (P, P, F, P, P, P)\n"
                     "Force (<0, 0, -F_slide>, 0)\nSlide (<0.02, 0, 0>)");
  EXPECT_THAT(d.message, HasSubstr("must be in contact"));
  EXPECT_THAT(one("Contact (face, face)\nFreeSpace ()\nLabelNormal (n1)").message,
              HasSubstr("LabelNormal: there is no contact normal to label"));
}

TEST(Validator, BoundsPositionGuardsByTheStatedMaximumGuardedDisplacement) {
  const auto d = one("Tolerance (0.002, 0.02; 0.005, 0.05)\nContact (edge, face)\n"
                     "AssignMode (P, P, F, F, P, P)\nForce (<0, 0, -F_slide>, 0)\n"
                     "GuardPosition (<0, 0, 0.01>, 0)\nSlide (<0, 0.05, 0>)");
  EXPECT_EQ(d.pos.line, 5);
  EXPECT_THAT(d.message, HasSubstr("|p_z| = 0.01 m exceeds the maximum guarded displacement 0.005 m"));
}

// --- other constructs -------------------------------------------------------------------------

TEST(Validator, RejectsANegativeTime) {
  const auto d = one("Time (-1)\nMove (<0, 0, 0.1>, 0)");
  EXPECT_EQ(d.pos.col, 7);
  EXPECT_THAT(d.message, HasSubstr("Time: t must be >= 0 s"));
}

TEST(Validator, RejectsAPivotWithoutContactPreloadOrSize) {
  EXPECT_THAT(one("AssignMode (P, P, F, P, P, P)\nForce (<0, 0, -F_stick>, 0)\n"
                  "Pivot (edge, face; 0.04; <-0.3, 0, 0>)").message,
              HasSubstr("Pivot: the slave must be in contact"));
  EXPECT_THAT(one("Contact (vertex, face)\nAssignMode (P, P, F, P, P, P)\n"
                  "Pivot (edge, face; 0.04; <-0.3, 0, 0>)").message,
              HasSubstr("Pivot: needs a force preload"));
  const auto d = one("Contact (vertex, face)\nAssignMode (P, P, F, P, P, P)\n"
                     "Force (<0, 0, -F_stick>, 0)\nPivot (edge, face; 0; <-0.3, 0, 0>)");
  EXPECT_EQ(d.pos.col, 20);
  EXPECT_THAT(d.message, HasSubstr("<dim> must be > 0 m"));
  EXPECT_THAT(one("Contact (vertex, face)\nAssignMode (P, P, F, P, P, P)\n"
                  "Force (<0, 0, -F_stick>, 0)\nPivot (edge, face; 0.04; 0)").message,
              HasSubstr("a pivot must rotate"));
}

TEST(Validator, RejectsARotationAboutAForceControlledAxis) {
  const auto d = one("Contact (edge, face)\nAssignMode (P, P, F, F, P, P)\n"
                     "Force (<0, 0, -F_stick>, 0)\nPivot (edge, face; 0.04; <-0.3, 0, 0>)");
  EXPECT_THAT(d.message, HasSubstr("o_x = -0.3 rotates about x"));
}

TEST(Validator, RejectsUseOfUndefinedLabelsAndFrames) {
  auto d = check("CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:tf9, z1:KB)");
  ASSERT_EQ(d.size(), 5u) << all(d);  // four undefined vectors and the frame tf9
  EXPECT_THAT(d[0].message, HasSubstr("<origin> 'cp1' is not a defined vector label"));
  EXPECT_THAT(all(d), HasSubstr("reference frame 'tf9' of <y-axis> is not a defined frame"));
  EXPECT_THAT(one("AssignFrame (tf2)").message, HasSubstr("AssignFrame: 'tf2' is not a defined frame"));
  EXPECT_THAT(one("Move (dp, 0)").message, HasSubstr("Move: p 'dp' is not a defined vector label"));
}

TEST(Validator, AcceptsAFrameBuiltFromDefinedLabelsAndAssignsIt) {
  const auto r = parse("Contact (edge, face)\nLabelContactPt (cp1)\nLabelNormal (n1)\n"
                       "LabelVector (x1, <1, 0, 0>)\nLabelVector (e1, <0, 1, 0>)\n"
                       "CreateFrame (tf1:KB; cp1:KB; x1:KB; e1:WST, n1:KB)\nAssignFrame (tf1)");
  ASSERT_TRUE(r.ok());
  Validator v;
  std::vector<Diagnostic> d;
  v.begin_stream(r.program.streams[0], d);
  for (const auto& c : r.program.streams[0].commands) v.check(c, d);
  EXPECT_TRUE(d.empty()) << all(d);
  EXPECT_EQ(v.state().task_frame, "tf1");
  EXPECT_EQ(v.state().labels.at("tf1"), LabelKind::kFrame);
  EXPECT_EQ(v.state().labels.at("cp1"), LabelKind::kVector);
}

TEST(Validator, RejectsADegenerateFrame) {
  const auto d = one("LabelVector (a, <1, 0, 0>)\nLabelVector (o, <0, 0, 0>)\n"
                     "CreateFrame (tf1:KB; o:KB; a:KB; a:KB, a:WST)");
  EXPECT_THAT(d.message, HasSubstr("<x-axis> and <y-axis> are the same vector 'a:KB'"));
}

TEST(Validator, RejectsRedefiningPredefinedLabelsAndMixingLabelKinds) {
  EXPECT_THAT(one("LabelVector (KB, <1, 0, 0>)").message,
              HasSubstr("'KB' is a predefined frame label and cannot be redefined"));
  EXPECT_THAT(all(check("CreateFrame (WST:KB; o:KB; a:KB; b:KB, c:KB)")),
              HasSubstr("'WST' is a predefined frame label"));
}

TEST(Validator, RejectsAVectorLabelReusedAsAFrameName) {
  const auto d = check("LabelVector (x, <1, 0, 0>)\nLabelVector (y, <0, 1, 0>)\n"
                       "LabelVector (z, <0, 0, 1>)\nCreateFrame (x:KB; x:KB; x:WST; y:KB, z:KB)");
  ASSERT_EQ(d.size(), 1u) << all(d);
  EXPECT_THAT(d[0].message, HasSubstr("'x' is already a vector label (defined at 1:14)"));
  EXPECT_THAT(all(check("CreateFrame (f:KB; KB:KB; KB:KB; KB:WST, KB:KB)")),
              HasSubstr("<origin> 'KB' is a frame label, not a vector"));
}

TEST(Validator, RejectsASecondGraspAndAGraspOfOneFeature) {
  const auto d = one("Grasp (a, b)\nGrasp (c, d)");
  EXPECT_EQ(d.pos.line, 2);
  EXPECT_THAT(d.message, HasSubstr("already holds a grasp (Grasp at 1:1); Release first"));
  EXPECT_TRUE(check("Grasp (a, b)\nRelease ()\nGrasp (c, d)").empty());
  EXPECT_THAT(one("Grasp (a, a)").message, HasSubstr("the same feature 'a'"));
}

TEST(Validator, RejectsAnInsertWithoutAGraspOrWithBadParameters) {
  EXPECT_THAT(one("Insert (peg, hole; <0, 0, -1>; 0.03, 0.0001; F_push)").message,
              HasSubstr("Insert: nothing is grasped"));
  const auto d = check("Grasp (a, b)\nInsert (peg, hole; 0; -0.03, 0; -F_push)");
  ASSERT_EQ(d.size(), 4u) << all(d);
  EXPECT_THAT(d[0].message, HasSubstr("axis must be a non-zero direction"));
  EXPECT_THAT(d[1].message, HasSubstr("depth must be > 0 m"));
  EXPECT_THAT(d[2].message, HasSubstr("clearance must be > 0 m"));
  EXPECT_THAT(d[3].message, HasSubstr("force must be a positive insertion force, got -F_push"));
  EXPECT_THAT(one("Grasp (a, b)\nGuardForce (<1, 0, 0>, 0)\nInsert (peg, hole; <0, 0, -1>; 0.03, 0.0001; F_push)").message,
              HasSubstr("monitors its own termination"));
}

TEST(Validator, RejectsInconsistentTolerances) {
  const auto d = check("Tolerance (0, 0.02; 0.005, 0.01)");
  ASSERT_EQ(d.size(), 2u) << all(d);
  EXPECT_THAT(d[0].message, HasSubstr("eps_p must be > 0 m"));
  EXPECT_THAT(d[1].message, HasSubstr("max_guard_o = 0.01 rad must be at least eps_o = 0.02 rad"));
}

TEST(Validator, ComputesGuardLimitsFromTheModelUncertainty) {
  const auto t = tolerances_from_uncertainty(0.002, 0.02);
  EXPECT_EQ(t.max_guard_p_m, 0.004);  // 2 * 0.002 is exact in binary up to the last bit
  EXPECT_EQ(t.max_guard_o_rad, 0.04);
  EXPECT_THROW(tolerances_from_uncertainty(0.0, 0.02), std::invalid_argument);
  EXPECT_THROW(tolerances_from_uncertainty(0.002, 0.02, 0.5), std::invalid_argument);
}

// --- streams: numbers increase, sequence numbers continue ------------------------------------

TEST(Validator, RejectsStreamNumbersThatDoNotIncrease) {
  const auto d = one("Stream 2 seq 1 {\n  Release ()\n}\nStream 2 seq 2 {\n}\n");
  EXPECT_EQ(d.pos.line, 4);
  EXPECT_THAT(d.message, HasSubstr("Stream 2: stream numbers must increase; the previous stream is 2"));
}

TEST(Validator, RejectsASequenceGapBetweenStreams) {
  const auto d = one("Stream 1 seq 17 {\n  Release ()\n  Release ()\n}\nStream 2 seq 20 {\n}\n");
  EXPECT_EQ(d.pos.line, 5);
  EXPECT_THAT(d.message, HasSubstr("seq 20 does not continue the previous stream; expected seq 19 "
                                   "(stream 1 ends at 18)"));
}

TEST(Validator, RejectsZeroStreamAndSequenceNumbers) {
  const auto d = check("Stream 0 seq 0 {\n}\n");
  ASSERT_EQ(d.size(), 2u) << all(d);
  EXPECT_THAT(d[0].message, HasSubstr("stream numbers start at 1"));
  EXPECT_THAT(d[1].message, HasSubstr("sequence numbers start at 1"));
}

TEST(Validator, KeepsStateAcrossStreams) {
  const auto d = check("Stream 1 seq 1 {\n  Contact (edge, face)\n  AssignMode (P, P, F, F, P, P)\n"
                       "  Force (<0, 0, -F_slide>, 0)\n}\nStream 2 seq 4 {\n  Slide (<0, 0.05, 0>)\n}\n");
  EXPECT_TRUE(d.empty()) << all(d);
}

TEST(Validator, ChecksAProgramThatContinuesFromAGivenState) {
  ValidatorState initial;
  initial.contact = ContactState::kDeclared;
  initial.selection[2] = Axis::kForce;
  initial.mode_assigned = true;
  initial.preload.value[2] = {-1.0, "F_slide"};
  const auto r = parse("Slide (<0, 0.05, 0>)");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(validate(r.program, initial).empty());
  EXPECT_FALSE(validate(r.program).empty());
}

TEST(Validator, ReportsAMalformedAstInsteadOfCrashing) {
  Program p;
  Stream s;
  Command c;
  c.op = Op::kPivot;  // no arguments at all
  c.pos = {1, 1};
  s.commands.push_back(c);
  p.streams.push_back(s);
  const auto d = validate(p);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_THAT(d[0].message, HasSubstr("Pivot: expected 3 ';'-separated group(s), got 0"));
}

}  // namespace
}  // namespace teleprog::lang
