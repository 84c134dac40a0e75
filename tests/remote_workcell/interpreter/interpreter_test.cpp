#include "remote_workcell/interpreter/interpreter.h"

#include "common/geometry/rpy.h"
#include "common/lang/parser.h"

#include <gtest/gtest.h>

namespace teleprog::interpreter {
namespace {

using State = transport::CommandStatus::State;

class InterpreterTest : public ::testing::Test {
 protected:
  InterpreterTest() : interp_(config()) {
    obs_.X_WE = geometry::make_pose_rpy(Vector3(0.5, 0.1, 0.3), Vector3(3.14159265358979, 0, 0));
  }
  static InterpreterConfig config() {
    InterpreterConfig c;
    c.X_WB = geometry::make_pose_rpy(Vector3(0, 0, 0.1), Vector3::Zero());
    c.forces.F_slide_N = 12.0;
    c.forces.F_stick_N = 20.0;
    return c;
  }
  // Feeds one command with the next seq; returns its status.
  transport::CommandStatus feed(const std::string& text, std::uint64_t stream = 1) {
    auto r = lang::parse_command(text);
    EXPECT_TRUE(r.ok()) << text;
    r.command.seq = next_seq_++;
    const auto out = interp_.receive(stream, index_++, r.command, 0.0, obs_);
    EXPECT_EQ(out.statuses.size(), 1u);
    return out.statuses.at(0);
  }
  Interpreter interp_;
  Observation obs_;
  std::uint64_t next_seq_ = 1;
  std::uint32_t index_ = 0;
};

TEST_F(InterpreterTest, TheSeedsEdgeFaceSlideBecomesAForceControlledSlidePrimitive) {
  EXPECT_EQ(feed("Contact (edge, face)").state, State::kAccepted);
  EXPECT_EQ(feed("AssignMode (P, P, F, F, P, P)").state, State::kAccepted);
  EXPECT_EQ(feed("Force (<0, 0, -F_slide>, 0)").state, State::kAccepted);
  EXPECT_EQ(feed("Slide (<0, 0.05, 0>)").state, State::kAccepted);
  const auto out = interp_.advance(1.0, obs_, false);
  ASSERT_TRUE(out.primitive.has_value());
  const auto& p = *out.primitive;
  EXPECT_EQ(p.kind, control::PrimitiveKind::kSlide);
  EXPECT_EQ(p.selection.to_string(), control::Selection::from_string("PPFFPP").to_string());
  EXPECT_DOUBLE_EQ(p.preload_T[2], -12.0) << "F_slide resolved from the workcell's value (B.5)";
  EXPECT_DOUBLE_EQ(p.displacement_T[1], 0.05);
  EXPECT_TRUE(p.X_WT.isApprox(config().X_WB)) << "task frame KB until AssignFrame";
  // Three non-motion commands done at once, then the slide started.
  ASSERT_EQ(out.statuses.size(), 4u);
  EXPECT_EQ(out.statuses[0].state, State::kDone);
  EXPECT_EQ(out.statuses[2].termination, "applied");
  EXPECT_EQ(out.statuses[3].state, State::kStarted);
  EXPECT_EQ(out.statuses[3].seq, 4u);
  EXPECT_TRUE(interp_.executing());
  EXPECT_FALSE(interp_.advance(1.1, obs_, true).primitive.has_value());
}

TEST_F(InterpreterTest, ThePivotGuardTorqueIsLTimesFStick) {
  feed("Contact (vertex, face)");
  feed("AssignMode (P, P, F, P, P, P)");
  feed("Force (<0, 0, -F_stick>, 0)");
  feed("GuardForce (0, <0.04*F_stick, 0, 0>)");
  feed("Pivot (edge, face; 0.04; <-0.3, 0, 0>)");
  const auto out = interp_.advance(0.0, obs_, false);
  ASSERT_TRUE(out.primitive.has_value());
  EXPECT_EQ(out.primitive->kind, control::PrimitiveKind::kPivot);
  EXPECT_DOUBLE_EQ(out.primitive->guards.force[3], 0.04 * 20.0);
  EXPECT_NEAR(out.primitive->displacement_T[3], -0.3, 1e-12);
  EXPECT_DOUBLE_EQ(out.primitive->pivot_dim_m, 0.04);
}

TEST_F(InterpreterTest, AnRpyAngleLeftAtZeroOnAForceAxisStaysZeroInTheRotationVector) {
  // The generator's edge/face pivot: rx force-controlled, the rotation about the edge (ry) with
  // a trace of rz. Converting RPY (0, 0.13, 2e-4) to a rotation vector gives rx ~ 1.3e-5 rad,
  // which the controller would reject as a displacement on an F axis; the command asked none.
  feed("Contact (edge, face)");
  feed("AssignMode (P, P, F, F, P, P)");
  feed("Force (<0, 0, -F_stick>, 0)");
  feed("Pivot (edge, face; 0.17; <0, 0.13, 0.0002>)");
  const auto out = interp_.advance(0.0, obs_, false);
  ASSERT_TRUE(out.primitive.has_value());
  EXPECT_EQ(out.primitive->displacement_T[3], 0.0);
  const Vector3 r = geometry::rotation_vector(geometry::rpy_to_matrix(Vector3(0, 0.13, 0.0002)));
  EXPECT_GT(std::abs(r.x()), 1e-6) << "the cross term this test is about";
  EXPECT_DOUBLE_EQ(out.primitive->displacement_T[4], r.y());
  EXPECT_DOUBLE_EQ(out.primitive->displacement_T[5], r.z());
  EXPECT_EQ(out.statuses.back().state, State::kStarted) << out.statuses.back().termination;
}

TEST_F(InterpreterTest, AnInvalidCommandIsRejectedNamingTheProblemAndChangesNothing) {
  feed("AssignMode (P, P, F, F, P, P)");
  const auto s = feed("Slide (<0, 0.05, 0>)");
  EXPECT_EQ(s.state, State::kRejected);
  EXPECT_NE(s.reason.find("Slide"), std::string::npos);
  EXPECT_NE(s.reason.find("contact"), std::string::npos) << s.reason;
  EXPECT_EQ(interp_.queued(), 1u) << "only the AssignMode is queued";
}

TEST_F(InterpreterTest, AFailureDiscardsTheQueueHaltsAndAlertsUntilResume) {
  feed("Move (<0, 0, -0.1>, 0)");
  feed("Move (<0.1, 0, 0>, 0)");
  feed("Move (<0, 0.1, 0>, 0)", 2);
  ASSERT_TRUE(interp_.advance(0.0, obs_, false).primitive.has_value());
  control::Report report;
  report.termination = control::Termination::kGuardNotMet;
  report.message = "guard not met within 0.02 m";
  report.final_F_T << 0, 0, -1, 0, 0, 0;
  const auto out = interp_.finish(report, 2.0, obs_);
  ASSERT_EQ(out.statuses.size(), 3u);
  EXPECT_EQ(out.statuses[0].state, State::kFailed);
  EXPECT_EQ(out.statuses[0].reason, "guard not met within 0.02 m");
  EXPECT_EQ(out.statuses[1].state, State::kDiscarded);
  EXPECT_EQ(out.statuses[2].seq, 3u) << "the later stream is discarded too";
  ASSERT_EQ(out.alerts.size(), 1u);
  EXPECT_NE(out.alerts[0].message.find("Move (<0, 0, -0.1>, 0) failed: guard not met"), std::string::npos)
      << out.alerts[0].message;
  EXPECT_EQ(out.alerts[0].wrench_E[2], -1.0);
  EXPECT_TRUE(interp_.halted());
  EXPECT_EQ(feed("Move (<0, 0, 0.1>, 0)", 3).state, State::kDiscarded);
  EXPECT_FALSE(interp_.advance(3.0, obs_, false).primitive.has_value());
  interp_.resume();
  EXPECT_EQ(feed("Move (<0, 0, 0.1>, 0)", 4).state, State::kAccepted);
  EXPECT_TRUE(interp_.advance(4.0, obs_, false).primitive.has_value());
}

TEST_F(InterpreterTest, ASuccessfulMotionIsDoneWithItsTerminationCause) {
  feed("GuardForce (<0, 0, F_contact>, 0)");
  feed("Move (<0, 0, -0.1>, 0)");
  const auto started = interp_.advance(0.0, obs_, false);
  ASSERT_TRUE(started.primitive.has_value());
  EXPECT_DOUBLE_EQ(started.primitive->guards.force[2], 5.0);
  // Move turns about the wrist: the task frame's origin is moved to the flange.
  EXPECT_TRUE(started.primitive->X_WT.translation().isApprox(obs_.X_WE.translation()));
  control::Report report;
  report.termination = control::Termination::kGuard;
  report.X_WE = obs_.X_WE;
  const auto out = interp_.finish(report, 1.0, obs_);
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, State::kDone);
  EXPECT_EQ(out.statuses[0].termination, control::to_string(control::Termination::kGuard));
  EXPECT_EQ(interp_.last_done_seq(), 2u);
  // The guard was consumed by its motion.
  feed("Move (<0, 0, 0.1>, 0)");
  const auto next = interp_.advance(1.0, obs_, false);
  ASSERT_TRUE(next.primitive.has_value());
  EXPECT_FALSE(next.primitive->guards.any());
}

TEST_F(InterpreterTest, CreateFrameOrthonormalisesAndAssignFrameMakesItTheTaskFrame) {
  obs_.in_contact = true;
  obs_.contact_p_W = Vector3(0.4, 0.2, 0.8);
  obs_.contact_n_W = Vector3(0, 0, 1);
  feed("Contact (vertex, face)");
  feed("LabelContactPt (cp1)");
  feed("LabelNormal (z1)");
  feed("LabelVector (x1, <1, 0, 0>)");
  feed("LabelVector (y1, <0.02, 1, 0.05>)");  // nearly orthogonal, as measured data are
  feed("CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)");
  feed("AssignFrame (tf1)");
  feed("AssignMode (P, P, F, P, P, P)");
  feed("Force (<0, 0, -F_stick>, 0)");
  feed("Slide (<0.01, 0, 0>)");
  const auto out = interp_.advance(0.0, obs_, false);
  ASSERT_TRUE(out.primitive.has_value()) << (out.statuses.empty() ? "" : out.statuses.back().reason);
  const Pose& X_WT = out.primitive->X_WT;
  EXPECT_TRUE(X_WT.translation().isApprox(obs_.contact_p_W, 1e-12));
  const geometry::Matrix3 R = X_WT.linear();
  EXPECT_TRUE((R.transpose() * R).isApprox(geometry::Matrix3::Identity(), 1e-12));
  EXPECT_TRUE(R.col(2).isApprox(Vector3::UnitZ(), 1e-12)) << "z along the sensed normal";
  EXPECT_NEAR(R.col(1).z(), 0.0, 1e-12) << "y made orthogonal to z";
}

TEST_F(InterpreterTest, LabellingANormalWithoutASensedContactFailsTheCommand) {
  feed("Contact (vertex, face)");
  feed("LabelNormal (n1)");
  const auto out = interp_.advance(0.0, obs_, false);
  ASSERT_GE(out.statuses.size(), 2u);
  EXPECT_EQ(out.statuses[1].state, State::kFailed);
  EXPECT_NE(out.statuses[1].reason.find("no contact is sensed"), std::string::npos);
  EXPECT_TRUE(interp_.halted());
}

}  // namespace
}  // namespace teleprog::interpreter
