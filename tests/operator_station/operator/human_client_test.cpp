// The person as a session client: her axes (in W) become the handle wrench in H through E's pose,
// speed and non-finite values are bounded, her actions become events, and her steps begin at each
// action and change of contacts, contact-mode steps falling back to the last free one.
#include "operator_station/operator/human_client.h"

#include "common/geometry/rpy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace teleprog::human {
namespace {

using geometry::Vector3;

const geometry::Pose kFlangeDown = geometry::make_pose(geometry::rpy_to_matrix(Vector3(M_PI, 0, 0)), Vector3(0.65, -0.15, 0.3));

session::SessionOutput seen_at(const geometry::Pose& X_WE) {
  session::SessionOutput o;
  o.seen.X_WE = X_WE;
  o.seen.held = "tool";
  o.seen.body_names = {"table", "tool", "block"};
  o.seen.X_WO = {geometry::Pose::Identity(), X_WE, geometry::make_pose(geometry::Matrix3::Identity(), X_WE.translation() + Vector3(0.01, 0, 0))};
  return o;
}

TEST(HumanClient, DownInTheWorldIsAlongZOfTheFlangeDownHandle) {
  HumanClient c(master::LoopParams{});
  HeldAxes down;
  down.axes = {0, 0, -1, 0, 0, 0};
  const master::Wrench w = c.wrench_H(down, kFlangeDown);
  // E (and H, with R_EH = I) flange down: E's z is W's -z, so W's -z is +z in H; 3 N at speed 1.
  EXPECT_NEAR(w.f.x(), 0, 1e-12);
  EXPECT_NEAR(w.f.y(), 0, 1e-12);
  EXPECT_NEAR(w.f.z(), 3.0, 1e-12);
  HeldAxes yaw;
  yaw.axes = {0, 0, 0, 0, 0, 1};
  yaw.speed = kFast;
  EXPECT_NEAR(c.wrench_H(yaw, kFlangeDown).tau.z(), -0.2 * kFast, 1e-12);
}

TEST(HumanClient, AxesAndSpeedAreBoundedAndNonFiniteReadingsAreZero) {
  HumanClient c(master::LoopParams{});
  HeldAxes h;
  h.axes = {5, -5, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0};
  h.speed = 100;
  c.set_axes(h);
  EXPECT_EQ(c.axes().axes[0], 1.0);
  EXPECT_EQ(c.axes().axes[1], -1.0);
  EXPECT_EQ(c.axes().axes[2], 0.0);
  EXPECT_EQ(c.axes().speed, kFast);
  const session::SessionInput in = c.input(seen_at(geometry::Pose::Identity()), 1.0);
  EXPECT_NEAR(in.op.handle.wrench_H.f.norm(), std::sqrt(2.0) * 3.0 * kFast, 1e-9);
}

TEST(HumanClient, TheClutchIsTheHandleButtonTheLoopWatches) {
  HumanClient c(master::LoopParams{});
  HeldAxes h;
  h.clutch = true;
  c.set_axes(h);
  EXPECT_EQ(c.input(seen_at(kFlangeDown), 0).op.handle.buttons & HumanClientParams{}.clutch_button, HumanClientParams{}.clutch_button);
}

TEST(HumanClient, ActionsBeginStepsAndAContactModeStepFallsBackToTheLastFreeOne) {
  HumanClient c(master::LoopParams{});
  session::SessionOutput o = seen_at(kFlangeDown);
  EXPECT_EQ(c.input(o, 0).step.id, 0);
  world::Contact contact;
  contact.f1.object = 1;
  contact.f2.object = 0;
  o.seen.contacts = {contact};
  o.seen.mode = filter::Mode::freeze;
  const session::StepMark touched = c.input(o, 0.1).step;  // the contact appeared
  EXPECT_EQ(touched.id, 1);
  EXPECT_FALSE(touched.needs_contact);
  c.queue(select_mode(filter::Mode::slide));
  const session::SessionInput slide = c.input(o, 0.2);
  ASSERT_EQ(slide.op.events.size(), 1u);
  EXPECT_EQ(slide.op.events[0].mode, filter::Mode::slide);
  EXPECT_EQ(slide.step.id, 2);
  EXPECT_TRUE(slide.step.needs_contact);
  EXPECT_EQ(slide.step.fallback, 0);  // step 0 began in free space
  EXPECT_EQ(c.input(o, 0.3).step.id, 2);  // nothing new: the same step
  EXPECT_TRUE(c.input(o, 0.3).op.events.empty());
}

TEST(HumanClient, GraspTakesTheObjectTouchingTheToolElseTheNearestMovableOne) {
  HumanClient c(master::LoopParams{});
  session::SessionOutput o = seen_at(kFlangeDown);
  EXPECT_EQ(c.grasp("", o.seen, {}), "nothing movable between the fingers (within 5 cm of E)");
  EXPECT_EQ(c.grasp("", o.seen, {"block"}), "");
  EXPECT_EQ(c.grasp("table", o.seen, {"block"}), "'table' is not movable");
  const session::SessionInput in = c.input(o, 0);
  ASSERT_EQ(in.op.events.size(), 1u);
  EXPECT_EQ(in.op.events[0].kind, master::OperatorEventKind::grasp);
  EXPECT_EQ(in.op.events[0].object, "block");
}

TEST(HumanClient, FinishMarksTheTaskDoneUntilARecoveryReopensIt) {
  HumanClient c(master::LoopParams{});
  session::SessionOutput o = seen_at(kFlangeDown);
  c.finish();
  EXPECT_TRUE(c.input(o, 0).task_done);
  o.recoveries = 1;
  EXPECT_FALSE(c.input(o, 1).task_done);
}

}  // namespace
}  // namespace teleprog::human
