// The Insert procedure's state machine (interpreter.cpp), driven with synthetic controller
// reports: which primitive each phase hands out, and how each report moves the procedure on.
#include "remote_workcell/interpreter/interpreter.h"

#include "common/lang/parser.h"

#include <gtest/gtest.h>

namespace teleprog::interpreter {
namespace {

using State = transport::CommandStatus::State;
using control::PrimitiveKind;
using control::Termination;

class InsertProcedureTest : public ::testing::Test {
 protected:
  InsertProcedureTest() : interp_(config()) {
    // Flange pointing down (z_E = -z_W) at (0.5, 0.1, 0.3).
    obs_.X_WE = geometry::make_pose(Vector3(1, -1, -1).asDiagonal().toDenseMatrix(), Vector3(0.5, 0.1, 0.3));
  }
  static InterpreterConfig config() {
    InterpreterConfig c;
    c.forces.F_push_N = 15.0;
    c.forces.F_contact_N = 5.0;
    return c;
  }
  void feed(const std::string& text) {
    auto r = lang::parse_command(text);
    ASSERT_TRUE(r.ok()) << text;
    r.command.seq = next_seq_++;
    const auto out = interp_.receive(1, index_++, r.command, 0.0, obs_);
    ASSERT_EQ(out.statuses.at(0).state, State::kAccepted) << text << ": " << out.statuses.at(0).reason;
  }
  // Grasped, Tolerance with 2 mm max guard (search radius 4 mm), then the Insert started.
  control::Primitive start_insert() {
    feed("Tolerance (0.001, 0.01; 0.002, 0.05)");
    feed("Grasp (peg.side1, peg.side2)");
    feed("Insert (peg.tip, hole.mouth; <0, 0, -1>; 0.015, 0.001; F_push)");
    auto out = interp_.advance(0.0, obs_, false);
    EXPECT_EQ(out.primitive->kind, PrimitiveKind::kGrasp);
    interp_.finish(report(Termination::kCompleted), 0.5, obs_);
    out = interp_.advance(0.5, obs_, false);
    EXPECT_TRUE(out.primitive.has_value());
    EXPECT_EQ(out.statuses.back().state, State::kStarted);
    return *out.primitive;
  }
  static control::Report report(Termination t, double achieved_z = 0.0, double f_z = 0.0) {
    control::Report r;
    r.termination = t;
    r.achieved_T[2] = achieved_z;
    r.final_F_T[2] = f_z;
    r.message = control::to_string(t);
    return r;
  }
  // Finishes the running primitive; expects no status (the procedure goes on) and returns the
  // next primitive.
  control::Primitive next(const control::Report& r) {
    const auto out = interp_.finish(r, 1.0, obs_);
    EXPECT_TRUE(out.statuses.empty()) << (out.statuses.empty() ? "" : out.statuses[0].reason);
    EXPECT_TRUE(interp_.executing());
    EXPECT_FALSE(interp_.advance(1.0, obs_, true).primitive.has_value()) << "not while the controller is busy";
    auto a = interp_.advance(1.0, obs_, false);
    EXPECT_TRUE(a.primitive.has_value());
    return a.primitive.value_or(control::Primitive{});
  }
  Interpreter interp_;
  Observation obs_;
  std::uint64_t next_seq_ = 1;
  std::uint32_t index_ = 0;
};

TEST_F(InsertProcedureTest, TheApproachIsAForceGuardedMoveAlongTheAxisInTheTaskFrame) {
  const auto p = start_insert();
  EXPECT_EQ(p.kind, PrimitiveKind::kMove);
  // Axis <0, 0, -1> in KB (= W here): z of the insertion frame points down.
  EXPECT_TRUE(p.X_WT.linear().col(2).isApprox(Vector3(0, 0, -1)));
  EXPECT_TRUE(p.X_WT.linear().isUnitary(1e-12));
  EXPECT_GT(p.X_WT.linear().determinant(), 0.0);
  EXPECT_DOUBLE_EQ(p.displacement_T[2], 0.015);
  EXPECT_DOUBLE_EQ(p.guards.force[2], 5.0) << "F_contact";
  EXPECT_EQ(p.selection.to_string(), "PPPPPP");
  EXPECT_DOUBLE_EQ(p.max_guard_m, 0.0) << "stops at the depth";
}

TEST_F(InsertProcedureTest, NoContactOnTheApproachMeansTheHoleWasEnteredDirectly) {
  start_insert();
  const auto out = interp_.finish(report(Termination::kGuardNotMet, 0.015), 2.0, obs_);
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kDone);
  EXPECT_EQ(out.statuses[0].termination, "inserted");
  EXPECT_NE(out.statuses[0].reason.find("inserted to 15.00 mm"), std::string::npos) << out.statuses[0].reason;
  EXPECT_FALSE(interp_.executing());
  EXPECT_FALSE(interp_.inserting());
}

TEST_F(InsertProcedureTest, ContactOnTheSurfacePressesSearchesAndInsertsWithLateralCompliance) {
  start_insert();
  // Contact after 1.5 mm commanded at 5 N: the tip is 1.5 - 5/5000 = 0.5 mm down (the surface).
  const auto press = next(report(Termination::kGuard, 0.0015, 5.0));
  EXPECT_EQ(interp_.insert_phase(), "press");
  EXPECT_EQ(press.kind, PrimitiveKind::kSlide);
  EXPECT_EQ(press.selection.to_string(), "PPFPPP");
  EXPECT_DOUBLE_EQ(press.preload_T[2], 15.0) << "F_push along the axis";
  EXPECT_TRUE(press.displacement_T.isZero());
  EXPECT_GT(press.duration_s, 0.0);
  // The press settles 2 mm deeper (15 N); then the first spiral leg: 0.8 mm (0.8 x clearance)
  // along x with a 1 mm drop guard on the force-controlled axis.
  const auto leg1 = next(report(Termination::kCompleted, 0.002, 15.0));
  EXPECT_EQ(interp_.insert_phase(), "search");
  EXPECT_EQ(leg1.kind, PrimitiveKind::kSlide);
  EXPECT_NEAR(leg1.displacement_T[0], 0.0008, 1e-12);
  EXPECT_DOUBLE_EQ(leg1.displacement_T[1], 0.0);
  EXPECT_DOUBLE_EQ(leg1.guards.position[2], 0.001);
  EXPECT_DOUBLE_EQ(leg1.preload_T[2], 15.0);
  const auto leg2 = next(report(Termination::kGuardNotMet));
  EXPECT_NEAR(leg2.displacement_T[1], 0.0008, 1e-12) << "the spiral turns to +y";
  const auto leg3 = next(report(Termination::kGuardNotMet));
  EXPECT_NEAR(leg3.displacement_T[0], -0.0016, 1e-12) << "then 2 pitches along -x";
  // The drop guard fires after 1 mm: the insertion, lateral axes at zero force, to the
  // surface + depth = 0.5 + 15 mm from a command at 1.5 + 2 + 1 mm: 11 mm more.
  const auto insert = next(report(Termination::kGuard, 0.001, 3.0));
  EXPECT_EQ(interp_.insert_phase(), "insertion");
  EXPECT_EQ(insert.kind, PrimitiveKind::kMove);
  EXPECT_EQ(insert.selection.to_string(), "FFPPPP");
  EXPECT_TRUE(insert.preload_T.isZero());
  EXPECT_NEAR(insert.displacement_T[2], 0.011, 1e-12);
  EXPECT_DOUBLE_EQ(insert.guards.force[2], 15.0);
  const auto out = interp_.finish(report(Termination::kGuardNotMet, 0.011), 9.0, obs_);
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kDone);
  EXPECT_EQ(out.statuses[0].termination, "inserted");
  EXPECT_NE(out.statuses[0].reason.find("after 3 leg(s)"), std::string::npos) << out.statuses[0].reason;
  EXPECT_EQ(interp_.last_done_seq(), 3u);
}

TEST_F(InsertProcedureTest, ASearchThatNeverDropsFailsNamingTheSearchAndItsRadius) {
  start_insert();
  next(report(Termination::kGuard, 0.0015, 5.0));
  next(report(Termination::kCompleted, 0.002, 15.0));
  Output out;
  int legs = 1;
  for (; legs < 100; ++legs) {
    out = interp_.finish(report(Termination::kGuardNotMet), 2.0, obs_);
    if (!out.statuses.empty()) break;
    const auto leg = interp_.advance(2.0, obs_, false).primitive;
    ASSERT_TRUE(leg.has_value());
    // Every leg stays within the 4 mm search square (Chebyshev radius 2 x max guard).
    EXPECT_LE(leg->displacement_T.head<2>().cwiseAbs().maxCoeff(), 0.008 + 1e-12);
  }
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kFailed);
  EXPECT_EQ(out.statuses[0].termination, "insert_search");
  EXPECT_NE(out.statuses[0].reason.find("Insert search failed: hole not found within the search radius 4.00 mm"),
            std::string::npos) << out.statuses[0].reason;
  // Legs 0.8, 0.8, 1.6, 1.6, ... clipped at 4 mm: 4 mm / 0.8 mm = 5 rings of two legs each side.
  EXPECT_GT(legs, 8);
  ASSERT_EQ(out.alerts.size(), 1u);
  EXPECT_TRUE(interp_.halted());
  EXPECT_FALSE(interp_.inserting());
}

TEST_F(InsertProcedureTest, StoppingShortOfTheDepthInTheInsertionIsAJam) {
  start_insert();
  // Contact 8 mm down (past the 2 mm where the surface can be): already in the hole.
  const auto insert = next(report(Termination::kGuard, 0.008, 6.0));
  EXPECT_EQ(insert.selection.to_string(), "FFPPPP");
  EXPECT_NEAR(insert.displacement_T[2], 0.007, 1e-12) << "depth from the start: 15 - 8 mm";
  const auto out = interp_.finish(report(Termination::kGuard, 0.001, 15.0), 3.0, obs_);
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kFailed);
  EXPECT_EQ(out.statuses[0].termination, "insert_jammed");
  // 9 mm commanded less 15 N / 5000 N/m of wrist compression: 6 mm of 15.
  EXPECT_NE(out.statuses[0].reason.find("Insert insertion failed: jammed at 6.00 mm of the depth 15.00 mm"),
            std::string::npos) << out.statuses[0].reason;
}

TEST_F(InsertProcedureTest, BottomingWithinTheDepthToleranceIsSuccess) {
  start_insert();
  next(report(Termination::kGuard, 0.008, 6.0));
  // 8 + 7 mm commanded, 10 N on the bottom: the tip is at 15 - 10/5000 m = 13 mm, within the
  // 2 mm depth tolerance (the jam test above is the case outside it).
  const auto out = interp_.finish(report(Termination::kGuard, 0.007, 10.0), 3.0, obs_);
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kDone) << out.statuses[0].reason;
  EXPECT_NE(out.statuses[0].reason.find("bottomed"), std::string::npos) << out.statuses[0].reason;
}

TEST_F(InsertProcedureTest, ASafetyStopInAnyPhaseFailsNamingThePhase) {
  start_insert();
  next(report(Termination::kGuard, 0.0015, 5.0));
  next(report(Termination::kCompleted, 0.002, 15.0));
  auto r = report(Termination::kSafetyHold);
  r.message = "safety: |f| = 61.0 N exceeds the limit 60.0 N";
  const auto out = interp_.finish(r, 3.0, obs_);
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kFailed);
  EXPECT_EQ(out.statuses[0].termination, "safety hold");
  EXPECT_EQ(out.statuses[0].reason, "Insert search failed: safety: |f| = 61.0 N exceeds the limit 60.0 N");
}

TEST_F(InsertProcedureTest, AnAbortDuringTheProcedureEndsItAtTheNextReport) {
  start_insert();
  interp_.abort(1.0, obs_);
  const auto out = interp_.finish(report(Termination::kGuard, 0.0015, 5.0), 1.5, obs_);
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kFailed);
  EXPECT_NE(out.statuses[0].reason.find("aborted"), std::string::npos);
  EXPECT_FALSE(interp_.executing());
  EXPECT_FALSE(interp_.advance(2.0, obs_, false).primitive.has_value());
}

}  // namespace
}  // namespace teleprog::interpreter
