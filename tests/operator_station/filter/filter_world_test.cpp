// The filter against the virtual world (tp_world): seeded property tests over random Δd and the
// scripted table/wall sequence of the issue.
#include "operator_station/filter/mode_controller.h"
#include "tests/operator_station/master/station_scene.h"

#include "common/geometry/rpy.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

namespace teleprog::filter {
namespace {

using station_test::CornerSceneOptions;
using station_test::make_corner_world;
using world::ContactType;

// Displacement of contact point p (from the wrist, W) under the filtered wrist motion in W.
Vector3 point_motion(const Displacement& d_W, const Vector3& p) {
  return d_W.t + geometry::rpy_to_matrix(d_W.r) * p - p;
}

struct Station {
  world::World w;
  ModeController mc;
  ConstraintSet constraints;
  const world::StepResult* last = nullptr;

  explicit Station(const CornerSceneOptions& o = {}) : w(make_corner_world(o)) {
    last = &w.evaluate();
    constraints = last->constraints;
  }
  const FilterOutput& step(const Displacement& delta_E) {
    const FilterOutput& out = mc.step(delta_E, w.X_WE(), constraints);
    last = &w.step(out.filtered);
    constraints = last->constraints;
    mc.update_contacts(constraints);
    return out;
  }
  int run_until(const Displacement& delta_E, const std::function<bool()>& done, int max_steps) {
    for (int i = 0; i < max_steps; ++i) {
      step(delta_E);
      if (done()) return i + 1;
    }
    return -1;
  }
  bool touches(const std::string& object) const {
    const int b = w.find_body(object);
    for (const auto& c : constraints) {
      if (c.object2 == b) return true;
    }
    return false;
  }
  const Constraint* with(const std::string& object) const {
    const int b = w.find_body(object);
    for (const auto& c : constraints) {
      if (c.object2 == b) return &c;
    }
    return nullptr;
  }
};

void expect_world_safe(const world::World& w, const world::StepResult& r, int step) {
  ASSERT_FALSE(r.penetration) << "step " << step;
  // The world keeps every wanted pair at d >= ε - penetration tolerance (world.h).
  EXPECT_GE(r.min_distance_m, w.params().epsilon_m - w.params().penetration_tolerance_m)
      << "step " << step << " status " << world::to_string(r.status) << " fraction " << r.fraction
      << " realigned " << r.realigned << " contacts " << r.contacts.size() << " blocking "
      << r.blocking_1 << "/" << r.blocking_2;
  EXPECT_NE(r.status, world::StepStatus::invalid_command) << "step " << step;
}

class RandomCommands : public ::testing::TestWithParam<unsigned> {};

TEST_P(RandomCommands, NeverPenetrateAndNeverViolateAConstraint) {
  const unsigned seed = GetParam();
  std::mt19937 rng(seed);
  CornerSceneOptions o;
  o.yaw_rad = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
  o.box_center_W = Vector3(0.15, 0, 0.08);
  o.second_wall = seed % 2 == 1;
  Station s(o);
  std::normal_distribution<double> gt(0, 6e-4), gr(0, 4e-3);
  std::uniform_int_distribution<int> pick(0, 9);
  int in_contact = 0, multi = 0, moved_in_contact = 0;
  for (int k = 0; k < 1500; ++k) {
    const int choice = pick(rng);
    if (choice == 0) s.mc.select(Mode::slide);
    if (choice == 1) s.mc.select(Mode::pivot);
    if (choice == 2) s.mc.select(Mode::free_general);
    // Biased towards the table/wall corner so contacts keep happening.
    const Displacement d{Vector3(gt(rng) + 3e-4, gt(rng) + (o.second_wall ? 3e-4 : 0.0), gt(rng) - 2e-4),
                         Vector3(gr(rng), gr(rng), gr(rng))};
    const ConstraintSet before = s.constraints;
    const FilterOutput& out = s.step(d);
    ASSERT_TRUE(out.filtered_W.t.allFinite() && out.filtered_W.r.allFinite());
    // The filter: no active constraint's contact point moves against its normal.
    for (std::size_t i = 0; i < before.size(); ++i) {
      EXPECT_GE(point_motion(out.filtered_W, before[i].p_EoC_W).dot(before[i].n_W), -1e-12)
          << "seed " << seed << " step " << k << " mode " << to_string(s.mc.mode()) << " constraint " << i;
    }
    expect_world_safe(s.w, *s.last, k);
    if (!before.empty()) {
      ++in_contact;
      if (!out.filtered.is_zero()) ++moved_in_contact;
    }
    if (before.size() >= 2) ++multi;
  }
  // The run exercised contact motion, several at once, and did move in contact.
  EXPECT_GT(in_contact, 300) << "seed " << seed;
  EXPECT_GT(multi, 20) << "seed " << seed;
  EXPECT_GT(moved_in_contact, 100) << "seed " << seed;
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomCommands, ::testing::Values(1u, 2u, 3u, 4u));

TEST(SurfaceTensionInTheWorld, SmallPullsKeepTheTableContactAndADecisivePullBreaksIt) {
  CornerSceneOptions o;
  o.box_center_W = Vector3(0, 0, 0.0502);  // 0.2 mm above the table
  Station s(o);
  s.run_until({Vector3(0, 0, -1e-4), Vector3::Zero()}, [&] { return s.touches("table"); }, 50);
  ASSERT_TRUE(s.touches("table"));
  s.mc.select(Mode::slide);
  for (int k = 0; k < 20; ++k) {
    s.step({Vector3(5e-4, 0, 1.5e-4), Vector3::Zero()});  // 0.15 mm away < ε = 0.2 mm
    ASSERT_TRUE(s.touches("table")) << k;
  }
  EXPECT_NEAR(s.w.X_WE().translation().x(), 20 * 5e-4, 1e-9);
  const FilterOutput& out = s.step({Vector3(0, 0, 5e-4), Vector3::Zero()});
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].kind, FilterEventKind::contact_break_intended);
  EXPECT_TRUE(s.constraints.empty());
  s.step({Vector3(0, 0, 1e-4), Vector3::Zero()});
  EXPECT_EQ(s.mc.mode(), Mode::free_general);
}

TEST(TumbleInTheWorld, ADecisiveTiltInPivotModeTipsTheCubeOntoAnEdgeWithoutPenetration) {
  // §5.7 Figure 5-c/d: the cube lies face/face on the table; in pivot mode the operator turns
  // the wrist about +x at 0.02 rad per step (a decisive rotation: above ξ and above the world's
  // 0.01 rad upgrade tolerance), moving it rigidly about the contact point as the scripted
  // operator does. The filter turns the cube about its -y bottom edge, the face lifts and the
  // contact becomes edge/face; every step stays at or above epsilon.
  CornerSceneOptions o;
  o.box_center_W = Vector3(0, 0, 0.0502);
  Station s(o);
  s.run_until({Vector3(0, 0, -1e-4), Vector3::Zero()}, [&] { return s.touches("table"); }, 50);
  ASSERT_TRUE(s.touches("table"));
  ASSERT_EQ(s.last->contacts.at(0).type, ContactType::face_face);
  s.mc.select(Mode::pivot);
  const Vector3 w_W(0.02, 0, 0);
  for (int k = 0; k < 5; ++k) {
    const Vector3 p_CE_W = -s.constraints.at(0).p_EoC_W;  // from the contact point to the wrist
    s.step({w_W.cross(p_CE_W), w_W});  // E is aligned with W in this scene
    expect_world_safe(s.w, *s.last, k);
  }
  ASSERT_EQ(s.last->contacts.size(), 1u);
  EXPECT_EQ(s.last->contacts[0].type, ContactType::edge_face);
  // Turned about x by about 5 x 0.02 rad (the first step may be cut at the face's lift-off).
  const Eigen::AngleAxisd turned(s.w.X_WE().linear());
  EXPECT_GT(turned.angle(), 0.06);
  EXPECT_NEAR(std::abs(turned.axis().x()), 1.0, 1e-6);
  // The edge that stayed down is the -y bottom edge (y = -0.05), still on the table.
  EXPECT_NEAR(s.last->contacts[0].p_W.y(), -0.05, 1e-3);
  EXPECT_NEAR(s.last->contacts[0].p_W.z(), s.w.params().epsilon_m, 1e-6);
}

TEST(ScriptedSequence, ApproachFreezeSlideCornerPivotAlignAndBreakFree) {
  CornerSceneOptions o;
  o.yaw_rad = 10 * M_PI / 180;  // a vertical edge meets the wall first
  o.box_center_W = Vector3(0.15, 0, 0.12);
  Station s(o);
  ASSERT_TRUE(s.constraints.empty());
  const double eps = s.w.params().epsilon_m;

  // 1. Free approach down to the table: the new contact freezes.
  ASSERT_GT(s.run_until({Vector3(0, 0, -1e-3), Vector3::Zero()}, [&] { return s.touches("table"); }, 200), 0);
  EXPECT_EQ(s.mc.mode(), Mode::freeze);
  EXPECT_EQ(s.with("table")->type, ContactType::face_face);
  const double z_table = s.w.X_WE().translation().z();
  EXPECT_NEAR(z_table, 0.1 + 0.05 + eps, 1e-6);  // E is 0.1 above the cube's centre
  // Frozen: commands do nothing.
  const Pose frozen = s.w.X_WE();
  s.step({Vector3(1e-3, 1e-3, 1e-3), Vector3(0.01, 0, 0)});
  EXPECT_TRUE(s.w.X_WE().isApprox(frozen, 1e-15));

  // 2. Slide to the wall (E's x is yawed 10°: command along W +x, expressed in E).
  s.mc.select(Mode::slide);
  const Vector3 along_x_E = s.w.X_WE().linear().transpose() * Vector3(1e-3, 0, 0);
  ASSERT_GT(s.run_until({along_x_E, Vector3::Zero()}, [&] { return s.touches("wall"); }, 300), 0);
  EXPECT_EQ(s.mc.mode(), Mode::freeze);
  ASSERT_TRUE(s.touches("table"));
  EXPECT_EQ(s.with("wall")->type, ContactType::edge_face);
  EXPECT_NEAR(std::abs(s.with("wall")->e_W.z()), 1.0, 1e-9);
  EXPECT_NEAR(s.w.X_WE().translation().z(), z_table, 1e-9);

  // 3. Two-contact slide along the corner: into both and along +y; only y changes.
  s.mc.select(Mode::slide);
  const Vector3 p0 = s.w.X_WE().translation();
  const Matrix3 R_EW = s.w.X_WE().linear().transpose();
  for (int k = 0; k < 40; ++k) s.step({R_EW * Vector3(1e-3, 1e-3, -1e-4), Vector3::Zero()});
  const Vector3 p1 = s.w.X_WE().translation();
  EXPECT_NEAR(p1.y() - p0.y(), 40e-3, 1e-9);
  EXPECT_NEAR(p1.x(), p0.x(), 1e-9);
  EXPECT_NEAR(p1.z(), p0.z(), 1e-9);
  EXPECT_TRUE(s.touches("table") && s.touches("wall"));

  // 4. Pivot about the wall edge until the cube's face lies on the wall (two-contact pivot,
  //    rotation about the table normal only).
  s.mc.select(Mode::pivot);
  const double z_before = s.w.X_WE().translation().z();
  const int steps = s.run_until({Vector3::Zero(), Vector3(0, 0, -0.01)},
                                [&] { return s.with("wall") && s.with("wall")->type == ContactType::face_face; }, 300);
  ASSERT_GT(steps, 0);
  EXPECT_EQ(s.mc.mode(), Mode::pivot);
  EXPECT_TRUE(s.touches("table"));
  EXPECT_EQ(s.with("table")->type, ContactType::face_face);
  EXPECT_NEAR(s.w.X_WE().translation().z(), z_before, 1e-9);
  const Vector3 x_E = s.w.X_WE().linear().col(0);
  EXPECT_NEAR(x_E.x(), 1.0, 1e-6);  // aligned with the wall normal
  // Both contacts are now face/face: the two-contact pivot refuses (no lower-order primary).
  const FilterOutput& refused = s.step({Vector3::Zero(), Vector3(0, 0, -0.01)});
  EXPECT_EQ(refused.status, FilterStatus::conditions_unmet);

  // 5. Decisive break to free space: slide mode, pull away from the wall and up.
  s.mc.select(Mode::slide);
  s.step({s.w.X_WE().linear().transpose() * Vector3(-2e-3, 0, 2e-3), Vector3::Zero()});
  EXPECT_TRUE(s.constraints.empty());
  s.step({Vector3(0, 0, 1e-3), Vector3::Zero()});
  EXPECT_EQ(s.mc.mode(), Mode::free_general);
  EXPECT_GT(s.w.X_WE().translation().z(), z_table + 2e-3);
}

}  // namespace
}  // namespace teleprog::filter
