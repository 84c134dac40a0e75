// Configuration changes in place (World::attach, detach, move_object, grasp, release,
// set_monitoring): each leaves the World exactly as a World built from scratch in the new
// configuration. Both are stepped through the same seeded motions (steps, relocations,
// evaluations) and every result must agree bit for bit: the broad phase's parked pairs, the warm
// starts and climb starts carried from the steps before the change must not show.
#include "operator_station/world/world.h"
#include "test_shapes.h"

#include <gtest/gtest.h>

#include <random>

namespace teleprog::world {
namespace {

using test::make;

const Pose kTool = make({0, 0, 0.1 + 2e-4 + 0.015 + 2e-4});  // 0.2 mm above the block's top
const Pose kLink = make({0.15, -0.25, 0.1 + 1.5e-3});  // the link's bottom 1.5 mm above the table

// Table and wall; block and crate resting 0.2 and 0.5 mm above the table, a far post (its pairs
// are parked), the gripper stand-in "tool" 0.2 mm above the block with E at its centre, and a
// stand-in arm link on its own frame, swaying about kLink (it hits the table now and then).
struct Site {
  Scene scene;
  World w;
  Site() : scene(make_scene()), w(scene, WorldParams{}, kTool) {
    const World::FrameId f = w.add_frame("link_frame", kLink);  // frame 1
    w.add_moving_body("link", f, Pose::Identity(), {Polyhedron::box({0.04, 0.04, 0.2})});
  }
  static Scene make_scene() {
    std::mt19937 rng(7);
    const Polyhedron crate = test::random_convex(rng, 60, 0.05);
    double zmin = 1e9;
    for (const auto& v : crate.vertices()) zmin = std::min(zmin, v.z());
    Scene s;
    s.objects.push_back(test::object("table", Polyhedron::box({1, 1, 0.1}), make({0, 0, -0.05})));
    s.objects.push_back(test::object("wall", Polyhedron::box({0.1, 1, 1}), make({0.5, 0, 0.5})));
    s.objects.push_back(test::object("block", Polyhedron::box({0.1, 0.1, 0.1}), make({0, 0, 0.05 + 2e-4}), false));
    s.objects.push_back(test::object("crate", crate, make({0.2, 0.1, 5e-4 - zmin}), false));
    s.objects.push_back(test::object("post", Polyhedron::box({0.05, 0.05, 0.3}), make({-0.35, -0.35, 0.15})));
    s.objects.push_back(test::object("tool", Polyhedron::box({0.06, 0.12, 0.03}), kTool, false));
    return s;
  }
};

// A World built from scratch in the configuration w is in now: the scene's objects where w has
// them, the same frames and moving bodies, the objects riding on E at w's poses there, the same
// MO, collision lists and realignment switch.
World rebuilt(const World& w, Scene scene) {
  for (auto& o : scene.objects) o.X_WO = w.body_pose(w.find_body(o.name));
  World fresh(scene, w.params(), w.X_WE());
  for (std::size_t f = 1; f < w.frame_count(); ++f) {
    fresh.add_frame(w.model().frame_name(static_cast<int>(f)), w.frame_pose(static_cast<int>(f)));
  }
  for (std::size_t b = 0; b < w.body_count(); ++b) {
    const BodyModel& body = w.model().body(static_cast<int>(b));
    if (body.scene_object >= 0) continue;
    std::vector<Polyhedron> pieces;
    for (int h : body.pieces) pieces.push_back(w.distance_engine().shape(h));
    fresh.add_moving_body(body.name, body.placement.frame, body.placement.X_FB, pieces);
  }
  for (std::size_t b = 0; b < w.body_count(); ++b) {
    const int i = static_cast<int>(b);
    if (w.model().body(i).scene_object >= 0 && w.body_frame(i) == World::kEndEffector) {
      fresh.attach(w.body_name(i), w.body_placement(i));
    }
  }
  if (!w.held().empty()) fresh.grasp(w.held());
  const detail::Monitoring& lists = w.data().monitoring;
  if (lists.explicit_lists) {
    fresh.set_monitoring(lists.wanted, lists.unwanted);
  } else {
    fresh.use_default_monitoring();
  }
  fresh.set_realign(w.realign());
  return fresh;
}

testing::AssertionResult same_patch(const ContactPatch& a, const ContactPatch& b) {
  if (a.size != b.size) return testing::AssertionFailure() << "patch size";
  for (int k = 0; k < a.size; ++k) {
    if (a.corners[static_cast<std::size_t>(k)] != b.corners[static_cast<std::size_t>(k)]) {
      return testing::AssertionFailure() << "patch corner " << k;
    }
  }
  return testing::AssertionSuccess();
}

testing::AssertionResult same_contact(const Contact& a, const Contact& b) {
  if (!(a.f1 == b.f1) || !(a.f2 == b.f2) || a.f1.convexity != b.f1.convexity || a.f2.convexity != b.f2.convexity) {
    return testing::AssertionFailure() << "features " << describe(a.f1, a.f2) << " vs " << describe(b.f1, b.f2);
  }
  if (a.type != b.type) return testing::AssertionFailure() << "type";
  if (a.p_W != b.p_W || a.c1_W != b.c1_W || a.c2_W != b.c2_W || a.n_W != b.n_W || a.e_W != b.e_W ||
      a.pivot_W != b.pivot_W) {
    return testing::AssertionFailure() << "points or directions";
  }
  if (a.distance_m != b.distance_m || a.misalignment_rad != b.misalignment_rad) {
    return testing::AssertionFailure() << "distance " << a.distance_m << " vs " << b.distance_m;
  }
  return same_patch(a.patch_W, b.patch_W);
}

testing::AssertionResult same_constraint(const Constraint& a, const Constraint& b) {
  if (a.f1 != b.f1 || a.f2 != b.f2 || a.type != b.type || a.object1 != b.object1 || a.object2 != b.object2 ||
      a.p_EoC_W != b.p_EoC_W || a.n_W != b.n_W || a.e_W != b.e_W) {
    return testing::AssertionFailure() << "constraint";
  }
  return same_patch(a.patch_EoP_W, b.patch_EoP_W);
}

// Every field equal, bit for bit.
testing::AssertionResult same_result(const StepResult& a, const StepResult& b) {
  if (a.status != b.status) return testing::AssertionFailure() << to_string(a.status) << " vs " << to_string(b.status);
  if (!(a.X_WE.matrix() == b.X_WE.matrix())) return testing::AssertionFailure() << "X_WE";
  if (a.fraction != b.fraction) return testing::AssertionFailure() << "fraction " << a.fraction << " vs " << b.fraction;
  if (a.blocking_1 != b.blocking_1 || a.blocking_2 != b.blocking_2) return testing::AssertionFailure() << "blocking pair";
  if (a.min_distance_m != b.min_distance_m) {
    return testing::AssertionFailure() << "min_distance_m " << a.min_distance_m << " vs " << b.min_distance_m;
  }
  if (a.penetration != b.penetration || a.realigned != b.realigned) return testing::AssertionFailure() << "flags";
  if (a.distance_queries != b.distance_queries) {
    return testing::AssertionFailure() << "distance queries " << a.distance_queries << " vs " << b.distance_queries;
  }
  if (a.contacts.size() != b.contacts.size() || a.constraints.size() != b.constraints.size()) {
    return testing::AssertionFailure() << a.contacts.size() << " contacts vs " << b.contacts.size();
  }
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    auto r = same_contact(a.contacts[k], b.contacts[k]);
    if (!r) return r << " (contact " << k << ")";
    auto c = same_constraint(a.constraints[k], b.constraints[k]);
    if (!c) return c << " (constraint " << k << ")";
  }
  return testing::AssertionSuccess();
}

// Seeded motions: E displaced in E, biased down and towards the wall (contacts happen often),
// turning by up to 0.03 rad; the link up to 2 mm from kLink (an unwanted collision with the
// table in about one step in eight). Every 9th call a relocation by 0.1 mm (the virtual
// slave's correction), every 13th an evaluation.
class Motions {
 public:
  explicit Motions(unsigned seed) : rng_(seed) {}
  const StepResult& next(World& w) {
    ++i_;
    geometry::Displacement d;
    d.t = Vector3(0.003 * u() + 0.0005, 0.003 * u(), 0.003 * u() - 0.001);
    d.r = Vector3(0.03 * u(), 0.03 * u(), 0.03 * u());
    Pose link = kLink;
    link.translation() += Vector3(0.002 * u(), 0.002 * u(), 0.002 * u());
    if (i_ % 13 == 0) return w.evaluate();
    if (i_ % 9 == 0) {
      Pose X = w.X_WE();
      X.translation() += 1e-4 * Vector3(u(), u(), u());
      return w.relocate(X, {link});
    }
    const Pose target = geometry::make_pose(w.X_WE().linear() * geometry::to_pose(d).linear(), w.X_WE().translation() + d.t);
    return w.step(target, {link});
  }

 private:
  double u() { return std::uniform_real_distribution<double>(-1, 1)(rng_); }
  std::mt19937 rng_;
  int i_ = 0;
};

// The live session's grasp of a block: the tool, MO until then, rides on E as a plain body.
void hold_block(Site& s) {
  s.w.grasp("tool");
  s.w.attach("tool");
  s.w.grasp("block");
}

// Steps w n times (warming its caches) with seed `seed`.
void run(Site& s, unsigned seed, int n) {
  Motions m(seed);
  for (int k = 0; k < n; ++k) m.next(s.w);
}

// Worlds a and b give the same results for n seeded motions.
void expect_same_motions(World& wa, World& wb, unsigned seed, int n) {
  Motions ma(seed), mb(seed);
  int contacts = 0, refused = 0;
  for (int k = 0; k < n; ++k) {
    const StepResult& a = ma.next(wa);
    const StepResult& b = mb.next(wb);
    ASSERT_TRUE(same_result(a, b)) << "motion " << k;
    contacts += static_cast<int>(a.contacts.size());
    refused += a.status == StepStatus::refused_unwanted_collision;
  }
  // The motions must really make contacts and refusals.
  EXPECT_GT(contacts, n / 4);
  EXPECT_GT(refused, n / 50);
}

// s.w and a World rebuilt in its configuration give the same results for n seeded motions.
void expect_as_rebuilt(Site& s, unsigned seed, int n = 200) {
  World fresh = rebuilt(s.w, s.scene);
  expect_same_motions(s.w, fresh, seed, n);
}

TEST(WorldConfiguration, TheToolBecomingARiderAndTheBlockTheMoLeavesTheWorldAsARebuiltOne) {
  Site s;
  s.w.grasp("tool");
  run(s, 1, 150);
  ASSERT_GT(s.w.parked_entries(), 0u) << "the change must meet parked pairs";
  s.w.attach("tool");
  s.w.grasp("block");
  EXPECT_EQ(s.w.held(), "block");
  EXPECT_EQ(s.w.body_frame(s.w.find_body("tool")), World::kEndEffector);
  expect_as_rebuilt(s, 2);
}

TEST(WorldConfiguration, ReleasingTheBlockAndGraspingTheToolAgainLeavesTheWorldAsARebuiltOne) {
  Site s;
  s.w.grasp("tool");
  run(s, 3, 60);
  s.w.attach("tool");
  s.w.grasp("block");
  run(s, 4, 150);
  const Pose X_WBlock = s.w.body_pose(s.w.find_body("block"));
  s.w.release();
  s.w.grasp("tool");
  EXPECT_EQ(s.w.body_frame(s.w.find_body("block")), World::kEnvironment);
  EXPECT_TRUE(s.w.body_pose(s.w.find_body("block")).isApprox(X_WBlock, 1e-15));  // where it was
  expect_as_rebuilt(s, 5);
}

TEST(WorldConfiguration, DetachingARiderLeavesTheWorldAsARebuiltOne) {
  Site s;
  s.w.grasp("tool");
  s.w.attach("crate");  // rides on E, not MO: its pairs with the environment are unwanted
  EXPECT_EQ(s.w.held(), "tool");
  run(s, 6, 150);
  s.w.detach("crate");
  EXPECT_EQ(s.w.body_frame(s.w.find_body("crate")), World::kEnvironment);
  expect_as_rebuilt(s, 7);
}

TEST(WorldConfiguration, MovingEnvironmentObjectsLeavesTheWorldAsARebuiltOne) {
  Site s;
  s.w.grasp("tool");
  run(s, 8, 150);
  ASSERT_GT(s.w.parked_entries(), 0u);
  // Sensed poses: the post 0.3 m closer (its parked pairs must wake), the crate turned and
  // shifted, the table 0.2 mm higher (the block resting on it is environment too).
  s.w.move_object("post", make({-0.05, -0.2, 0.15}));
  s.w.move_object("crate", make({0.15, 0.12, 0.03}, {0, 0, 0.4}));
  s.w.move_object("table", make({0, 0, -0.0498}));
  EXPECT_TRUE(s.w.body_pose(s.w.find_body("table")).isApprox(make({0, 0, -0.0498}), 0.0));
  expect_as_rebuilt(s, 9);
}

TEST(WorldConfiguration, AHeldBlockPushingTheCrateWithOtherListsLeavesTheWorldAsARebuiltOne) {
  Site s;
  hold_block(s);
  run(s, 10, 100);
  // The crate is pushed by the block (§6.4): both ride on E with wanted contacts, the tool and
  // the link must keep clear.
  s.w.attach("block");
  s.w.grasp("crate");
  std::vector<NamePair> wanted, unwanted;
  for (const char* env : {"table", "wall", "post"}) {
    wanted.emplace_back("crate", env);
    wanted.emplace_back("block", env);
    unwanted.emplace_back("tool", env);
    unwanted.emplace_back("link", env);
  }
  s.w.set_monitoring(wanted, unwanted);
  expect_as_rebuilt(s, 11);
  // The push ends: the crate stays where it is, the block is MO again, default lists.
  s.w.release();
  s.w.grasp("block");
  s.w.use_default_monitoring();
  expect_as_rebuilt(s, 12);
}

TEST(WorldConfiguration, SeparatingAfterAnEnvironmentUpdateIntoTheHeldBlockMatchesARebuiltWorld) {
  Site s;
  hold_block(s);
  run(s, 13, 100);
  // The table sensed 0.5 mm higher than the model had it: into the block, wherever it rests
  // (the link lifted clear first: separate() moves E only).
  s.w.set_frame_pose(1, make({0.15, -0.25, 0.2}));
  const Pose X_WT = s.w.body_pose(s.w.find_body("table"));
  s.w.move_object("table", Pose(Eigen::Translation3d(0, 0, 5e-4) * X_WT));
  World fresh = rebuilt(s.w, s.scene);
  const double moved = s.w.separate(0.005);
  EXPECT_GT(moved, 5e-4 - 1e-6);
  EXPECT_EQ(moved, fresh.separate(0.005));
  EXPECT_TRUE(s.w.X_WE().matrix() == fresh.X_WE().matrix());
  expect_same_motions(s.w, fresh, 14, 200);
}

TEST(WorldConfiguration, AnAttachedObjectRidesOnEAndItsPairsWithTheEnvironmentAreUnwanted) {
  Site s;
  s.w.grasp("tool");
  s.w.attach("block");
  const int block = s.w.find_body("block");
  const Pose X_EB = s.w.X_WE().inverse() * s.w.body_pose(block);
  // Down onto the table: the block's bottom 0.2 mm above it, so a 1 mm motion meets it.
  const StepResult& r = s.w.step(geometry::Displacement{{0.01, 0, -1e-3}, {0, 0, 0}});
  EXPECT_EQ(r.status, StepStatus::refused_unwanted_collision);
  EXPECT_EQ(r.blocking_1, "block");
  EXPECT_EQ(r.blocking_2, "table");
  const StepResult& up = s.w.step(geometry::Displacement{{0.01, 0, 2e-3}, {0, 0, 0}});
  EXPECT_EQ(up.status, StepStatus::ok);
  EXPECT_TRUE((s.w.X_WE().inverse() * s.w.body_pose(block)).isApprox(X_EB, 1e-12));  // it rode along
}

TEST(WorldConfiguration, GraspingAnObjectThatRidesOnEKeepsItsPoseThere) {
  Site s;
  const Pose X_EC = make({0.1, 0, -0.05}, {0, 0, 0.2});
  s.w.attach("crate", X_EC);
  s.w.step(geometry::Displacement{{0, 0, 0.02}, {0, 0, 0.1}});
  s.w.grasp("crate");
  EXPECT_EQ(s.w.held(), "crate");
  EXPECT_TRUE(s.w.body_placement(s.w.find_body("crate")).isApprox(X_EC, 0.0));
  // Grasping another: the crate, grasped while on E, still goes back to the environment (as a
  // release), unless attached again first.
  s.w.grasp("tool");
  EXPECT_EQ(s.w.body_frame(s.w.find_body("crate")), World::kEnvironment);
}

TEST(WorldConfiguration, ChangesNamingWhatCannotChangeThrowAndChangeNothing) {
  Site s;
  s.w.grasp("tool");
  EXPECT_THROW(s.w.attach("table"), std::invalid_argument);  // fixed
  EXPECT_THROW(s.w.attach("link"), std::invalid_argument);   // a moving body, not a scene object
  EXPECT_THROW(s.w.attach("nothing"), std::invalid_argument);
  EXPECT_THROW(s.w.detach("nothing"), std::invalid_argument);
  EXPECT_THROW(s.w.move_object("tool", kTool), std::invalid_argument);  // rides on E
  Pose bad = kTool;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(s.w.move_object("crate", bad), std::invalid_argument);
  EXPECT_THROW(s.w.attach("crate", bad), std::invalid_argument);
  try {
    s.w.move_object("tool", kTool);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'tool' rides on E"), std::string::npos) << e.what();
  }
  s.w.detach("crate");  // in the environment already: nothing to do
  EXPECT_EQ(s.w.held(), "tool");
  EXPECT_EQ(s.w.body_frame(s.w.find_body("crate")), World::kEnvironment);
  expect_as_rebuilt(s, 15, 50);
}

}  // namespace
}  // namespace teleprog::world
