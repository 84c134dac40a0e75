// The §6 mode state machine: automatic freeze, selections, decisive actions, pushing.
#include "operator_station/filter/mode_controller.h"

#include <gtest/gtest.h>

namespace teleprog::filter {
namespace {

using world::ContactType;

Constraint contact_with(int object2, const Vector3& n, ContactType type = ContactType::face_face) {
  Constraint c;
  c.object1 = 0;
  c.object2 = object2;
  c.n_W = n;
  c.p_EoC_W = Vector3(0, 0, -0.15);
  c.type = type;
  return c;
}

bool has(const std::vector<ControllerEvent>& ev, ControllerEventKind k) {
  for (const auto& e : ev) {
    if (e.kind == k) return true;
  }
  return false;
}

const Displacement kDown{Vector3(0, 0, -1e-3), Vector3::Zero()};
const Displacement kAlong{Vector3(1e-3, 0, -1e-4), Vector3::Zero()};

TEST(ModeController, FreeMotionUntilANewContactFreezesIt) {
  ModeController mc;
  const FilterOutput& a = mc.step(kDown, Pose::Identity(), {});
  EXPECT_EQ(mc.mode(), Mode::free_general);
  EXPECT_NEAR((a.filtered.t - kDown.t).norm(), 0, 1e-15);
  const ConstraintSet table = {contact_with(1, Vector3::UnitZ())};
  const FilterOutput& b = mc.step(kAlong, Pose::Identity(), table);
  EXPECT_EQ(mc.mode(), Mode::freeze);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::new_contact_frozen));
  EXPECT_EQ(b.status, FilterStatus::frozen);
  EXPECT_TRUE(b.filtered.is_zero());
}

TEST(ModeController, SlideIsSelectedAndASecondObjectFreezesAgain) {
  ModeController mc;
  const ConstraintSet table = {contact_with(1, Vector3::UnitZ())};
  mc.step(kAlong, Pose::Identity(), table);
  mc.select(Mode::slide);
  const FilterOutput& s = mc.step(kAlong, Pose::Identity(), table);
  EXPECT_EQ(mc.mode(), Mode::slide);
  EXPECT_NEAR((s.filtered.t - Vector3(1e-3, 0, 0)).norm(), 0, 1e-15);
  // The same pair changing type (an upgrade) is not a new contact...
  ConstraintSet upgraded = {contact_with(1, Vector3::UnitZ(), ContactType::edge_face)};
  mc.step(kAlong, Pose::Identity(), upgraded);
  EXPECT_EQ(mc.mode(), Mode::slide);
  // ...a wall is.
  ConstraintSet both = {contact_with(1, Vector3::UnitZ()), contact_with(2, -Vector3::UnitX())};
  mc.step(kAlong, Pose::Identity(), both);
  EXPECT_EQ(mc.mode(), Mode::freeze);
  // Losing the wall (broken, table remains) keeps the contact mode.
  mc.select(Mode::slide);
  mc.step(kAlong, Pose::Identity(), both);
  mc.step(kAlong, Pose::Identity(), table);
  EXPECT_EQ(mc.mode(), Mode::slide);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::contact_broken));
}

TEST(ModeController, LosingEveryContactReturnsToTheRememberedFreeSubMode) {
  ModeController mc;
  mc.select(Mode::free_freeze_orientation);
  mc.step(kDown, Pose::Identity(), {});
  EXPECT_EQ(mc.mode(), Mode::free_freeze_orientation);
  const ConstraintSet table = {contact_with(1, Vector3::UnitZ())};
  mc.step(kDown, Pose::Identity(), table);
  mc.select(Mode::free_freeze_position);  // refused in contact, remembered
  mc.step(kDown, Pose::Identity(), table);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::mode_refused));
  EXPECT_EQ(mc.mode(), Mode::freeze);
  mc.step(kDown, Pose::Identity(), {});
  EXPECT_EQ(mc.mode(), Mode::free_freeze_position);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::contact_lost));
}

TEST(ModeController, ContactModesAndPushAreRefusedWhereTheyCannotApply) {
  ModeController mc;
  mc.select(Mode::slide);
  mc.step(kDown, Pose::Identity(), {});
  EXPECT_EQ(mc.mode(), Mode::free_general);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::mode_refused));
  const ConstraintSet table = {contact_with(1, Vector3::UnitZ())};
  mc.step(kDown, Pose::Identity(), table);
  mc.select(Mode::push);
  mc.step(kDown, Pose::Identity(), table);
  EXPECT_EQ(mc.mode(), Mode::freeze);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::mode_refused));
}

TEST(ModeController, ADecisivePushEntersPushingAndADecisivePullLeavesIt) {
  ModeController mc;
  mc.set_pushable(5, 0.4);
  const ConstraintSet block = {contact_with(5, -Vector3::UnitX())};  // pushable face at +x
  mc.step(Displacement{}, Pose::Identity(), block);                    // new contact: freeze
  const FilterOutput& soft = mc.step({Vector3(0.5e-3, 0, 0), Vector3::Zero()}, Pose::Identity(), block);
  EXPECT_EQ(mc.mode(), Mode::freeze);  // not decisive
  EXPECT_TRUE(soft.filtered.is_zero());
  mc.step({Vector3(2e-3, 0, 0), Vector3::Zero()}, Pose::Identity(), block);
  EXPECT_EQ(mc.mode(), Mode::push);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::push_started));
  EXPECT_EQ(mc.events().back().object, 5);
  EXPECT_EQ(mc.push().pushed_object, 5);
  EXPECT_DOUBLE_EQ(mc.push().mu, 0.4);
  EXPECT_EQ(mc.push().p_EoC_E, Vector3(0, 0, -0.15));  // the pushing contact, in E (= W here)
  // The station attached the block: its support contact is now the constraint (no freeze).
  const ConstraintSet support = {contact_with(1, Vector3::UnitZ())};
  const FilterOutput& p = mc.step({Vector3(1e-3, 0, -1e-4), Vector3::Zero()}, Pose::Identity(), support);
  EXPECT_EQ(mc.mode(), Mode::push);
  EXPECT_NEAR((p.filtered.t - Vector3(1e-3, 0, 0)).norm(), 0, 1e-15);
  mc.step({Vector3(-2e-3, 0, 0), Vector3::Zero()}, Pose::Identity(), support);
  EXPECT_TRUE(has(mc.events(), ControllerEventKind::push_ended));
  EXPECT_EQ(mc.mode(), Mode::freeze);
  EXPECT_FALSE(mc.push().active);
}

TEST(ModeController, PushingResumesInAFreshControllerWithTheCarriedState) {
  // The live station rebuilds its world (and loop) when pushing starts; the new controller
  // continues the push with the old state and the object's new body index.
  ModeController mc;
  PushState state;
  state.active = true;
  state.pushed_object = 7;
  state.n_p_W = -Vector3::UnitX();
  state.mu = 0.3;
  mc.resume_push(state);
  EXPECT_EQ(mc.mode(), Mode::push);
  const ConstraintSet support = {contact_with(1, Vector3::UnitZ())};
  const FilterOutput& p = mc.step({Vector3(1e-3, 0, -1e-4), Vector3::Zero()}, Pose::Identity(), support);
  EXPECT_EQ(mc.mode(), Mode::push);
  EXPECT_NEAR((p.filtered.t - Vector3(1e-3, 0, 0)).norm(), 0, 1e-15);
  mc.step({Vector3(-2e-3, 0, 0), Vector3::Zero()}, Pose::Identity(), support);
  ASSERT_TRUE(has(mc.events(), ControllerEventKind::push_ended));
  EXPECT_EQ(mc.events().back().object, 7);
  PushState inactive;
  try {
    mc.resume_push(inactive);
    FAIL() << "an inactive push state was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "resume_push: the push state is not active (pushed_object -1)");
  }
}

}  // namespace
}  // namespace teleprog::filter
