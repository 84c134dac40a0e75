// The world step (§5.4, §5.6, §5.7): stop exactly at d = epsilon, never penetrate, the smallest t
// over all monitored pairs wins, unwanted collisions refuse the motion and name both objects, and
// the Figure 5 tumbling sequence edge/face -> face/face -> edge/face without penetration.
#include "operator_station/world/world.h"
#include "test_shapes.h"

#include <gtest/gtest.h>

namespace teleprog::world {
namespace {

using test::make;
constexpr double kPi = 3.14159265358979323846;

const Polyhedron kBlock = Polyhedron::box({0.1, 0.1, 0.1});

Scene table_wall_block(const Pose& X_WBlock) {
  Scene s;
  s.objects.push_back(test::object("table", Polyhedron::box({1, 1, 0.1}), make({0, 0, -0.05})));
  s.objects.push_back(test::object("wall", Polyhedron::box({0.1, 1, 1}), make({0.5, 0, 0.5})));
  s.objects.push_back(test::object("block", kBlock, X_WBlock, false));
  return s;
}

// Exact certified reference distance of the block against every environment object.
double min_exact_distance(const World& w) {
  const int block = w.find_body("block");
  double best = 1e9;
  for (std::size_t b = 0; b < w.body_count(); ++b) {
    if (static_cast<int>(b) == block || w.body_name(static_cast<int>(b)).rfind("link", 0) == 0) continue;
    const ExactDistance d = exact_convex_distance(w.body_shape(block), w.body_pose(block),
                                                  w.body_shape(static_cast<int>(b)),
                                                  w.body_pose(static_cast<int>(b)));
    best = std::min(best, d.overlapping ? -1.0 : d.distance_m);
  }
  return best;
}

// Contact is decided to 1e-9 m (penetration tolerance) and the stop lands within 1e-9 m of
// epsilon: tolerances below are that bound.
constexpr double kStopTol = 1e-9;

TEST(WorldStep, AnApproachStopsExactlyAtEpsilonWithTheEq9Fraction) {
  World w(table_wall_block(make({0, 0, 0.15})), WorldParams{}, make({0, 0, 0.15}));
  w.grasp("block");
  const double eps = w.params().epsilon_m;
  const StepResult& r = w.step(make({0, 0, -0.05}));  // 0.2 m down; the gap is 0.1 m
  EXPECT_EQ(r.status, StepStatus::stopped_at_contact);
  // Eq. 9: t = -(d - eps) / delta_d with d = 0.1 and delta_d = -0.2.
  EXPECT_NEAR(r.fraction, (0.1 - eps) / 0.2, 1e-12);
  EXPECT_NEAR(min_exact_distance(w), eps, kStopTol);
  EXPECT_EQ(r.blocking_1, "block");
  EXPECT_EQ(r.blocking_2, "table");
  EXPECT_FALSE(r.penetration);
  // Pushing further in is refused entirely (t = 0) and the block stays at epsilon.
  const StepResult& r2 = w.step(geometry::Displacement{{0, 0, -0.01}, {0, 0, 0}});
  EXPECT_EQ(r2.status, StepStatus::stopped_at_contact);
  EXPECT_NEAR(r2.fraction, 0.0, 1e-12);
  EXPECT_NEAR(min_exact_distance(w), eps, kStopTol);
  // Sliding along the table is free (t = 1) and keeps the contact.
  const StepResult& r3 = w.step(geometry::Displacement{{0.02, 0.01, 0}, {0, 0, 0}});
  EXPECT_EQ(r3.status, StepStatus::ok);
  ASSERT_EQ(r3.contacts.size(), 1u);
  EXPECT_EQ(r3.contacts[0].type, ContactType::face_face);
}

TEST(WorldStep, TheSmallestContactCoefficientOverAllPairsWins) {
  // Block 0.08 m above the table and 0.1 m from the wall, commanded (0.3, 0, -0.2).
  const Pose X0 = make({0.30, 0, 0.13});  // right face at x = 0.35, the wall face at 0.45
  World w(table_wall_block(X0), WorldParams{}, X0);
  w.grasp("block");
  const double eps = w.params().epsilon_m;
  const double t_table = (0.08 - eps) / 0.2, t_wall = (0.1 - eps) / 0.3;
  const StepResult& r = w.step(make(X0.translation() + Vector3(0.3, 0, -0.2)));
  EXPECT_NEAR(r.fraction, std::min(t_table, t_wall), 1e-12);
  EXPECT_EQ(r.blocking_2, t_table < t_wall ? "table" : "wall");
  EXPECT_NEAR(min_exact_distance(w), eps, kStopTol);
}

TEST(WorldStep, AnUnwantedCollisionRefusesTheMotionAndNamesBothObjects) {
  const Pose X0 = make({0, 0, 0.3});
  Scene scene = table_wall_block(make({0, 0, 0.3}));
  World w(std::move(scene), WorldParams{}, X0);
  w.grasp("block");
  // A stand-in arm link hanging 0.15 m below E, 0.1 m wide: its bottom is 0.1 m above the table
  // while the block's is 0.25 m above.
  const World::FrameId link_frame = w.add_frame("link3_frame", make({0.2, 0, 0.25}));
  w.add_moving_body("link3", link_frame, Pose::Identity(), {Polyhedron::box({0.1, 0.1, 0.2})});
  w.set_monitoring({{"block", "table"}, {"block", "wall"}}, {{"link3", "table"}, {"link3", "wall"}});
  const Pose link0 = w.frame_pose(link_frame);
  const StepResult& r = w.step(make({0, 0, 0.1}), {make({0.2, 0, 0.05})});
  EXPECT_EQ(r.status, StepStatus::refused_unwanted_collision);
  EXPECT_EQ(r.blocking_1, "link3");
  EXPECT_EQ(r.blocking_2, "table");
  EXPECT_EQ(r.fraction, 0.0);
  EXPECT_TRUE(w.X_WE().isApprox(X0, 0.0));  // frozen
  EXPECT_TRUE(w.frame_pose(link_frame).isApprox(link0, 0.0));
  // A motion that keeps the link clear is accepted.
  const StepResult& ok = w.step(make({0, 0, 0.35}), {make({0.2, 0, 0.3})});
  EXPECT_EQ(ok.status, StepStatus::ok);
}

TEST(WorldStep, AWantedContactBeforeTheUnwantedOneStopsWithoutRefusal) {
  Scene scene = table_wall_block(make({0, 0, 0.3}));
  World w(std::move(scene), WorldParams{}, make({0, 0, 0.3}));
  w.grasp("block");
  const World::FrameId f = w.add_frame("link3_frame", make({0.2, 0, 0.45}));
  w.add_moving_body("link3", f, Pose::Identity(), {Polyhedron::box({0.1, 0.1, 0.1})});
  w.set_monitoring({{"block", "table"}}, {{"link3", "table"}});
  const StepResult& r = w.step(make({0, 0, -0.2}), {make({0.2, 0, -0.05})});
  EXPECT_EQ(r.status, StepStatus::stopped_at_contact);
  EXPECT_EQ(r.blocking_2, "table");
  EXPECT_EQ(r.blocking_1, "block");
}

TEST(WorldStep, SeededRandomMotionsNeverPenetrate) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  const Pose X0 = make({0.3, 0.1, 0.08}, {0.2, 0.1, 0.3});
  World w(table_wall_block(X0), WorldParams{}, X0);
  w.grasp("block");
  const double eps = w.params().epsilon_m;
  int stops = 0;
  for (int i = 0; i < 600; ++i) {
    // Biased towards the table (-z) and the wall (+x) so that contacts happen often.
    geometry::Displacement d;
    d.t = Vector3(0.004 * u(rng) + 0.001, 0.004 * u(rng), 0.004 * u(rng) - 0.001);
    d.r = Vector3(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
    const Pose target = geometry::make_pose(
        w.X_WE().linear() * geometry::to_pose(d).linear(), w.X_WE().translation() + d.t);
    const StepResult& r = w.step(target);
    stops += r.status == StepStatus::stopped_at_contact;
    ASSERT_GE(min_exact_distance(w), eps - kStopTol) << "step " << i;
    ASSERT_FALSE(r.penetration) << "step " << i;
  }
  EXPECT_GT(stops, 50);  // the sequence must really test contacts
}

TEST(WorldStep, TumblingABlockGoesEdgeFaceThenFaceFaceThenEdgeFaceWithoutPenetration) {
  // Figure 5: the block rests on its bottom-left edge (along y at x = -0.05) tilted by 0.1 rad;
  // the operator pivots it clockwise (seen from -y: right side down) about that edge.
  const double eps = 1e-4;
  const double tilt = 0.1;
  const Vector3 left_edge(-0.05, 0, eps);
  Pose X = make({0, 0, 0.05 + eps});
  X = test::rotate_about(X, left_edge, Vector3::UnitY(), -tilt);  // right side up
  World w(table_wall_block(X), WorldParams{}, X);
  w.set_monitoring({{"block", "table"}}, {});
  w.grasp("block");
  EXPECT_EQ(w.evaluate().contacts.at(0).type, ContactType::edge_face);
  std::vector<ContactType> seen;
  auto record = [&](const StepResult& r) {
    ASSERT_FALSE(r.penetration);
    ASSERT_GE(min_exact_distance(w), eps - kStopTol);
    ASSERT_EQ(r.contacts.size(), 1u);
    if (seen.empty() || seen.back() != r.contacts[0].type) seen.push_back(r.contacts[0].type);
  };
  record(w.evaluate());
  // (a)->(c): 0.035 rad per step about the left edge; the 3rd step is cut at face/face. (The
  // remaining tilt after 2 steps, 0.03 rad, stays clear of the 0.01 rad upgrade tolerance.)
  double fraction = 1;
  for (int i = 0; i < 3; ++i) {
    const StepResult& r = w.step(test::rotate_about(w.X_WE(), left_edge, Vector3::UnitY(), 0.035));
    record(r);
    fraction = r.fraction;
  }
  EXPECT_NEAR(fraction, (tilt - 2 * 0.035) / 0.035, 1e-6);  // t < 1 lands exactly on face/face
  EXPECT_EQ(seen.back(), ContactType::face_face);
  // (d)->(e): the pivot persists, now about the bottom-right edge: allowed, edge/face again.
  const Vector3 right_edge(0.05, 0, eps);
  for (int i = 0; i < 3; ++i) {
    const StepResult& r = w.step(test::rotate_about(w.X_WE(), right_edge, Vector3::UnitY(), 0.03));
    EXPECT_EQ(r.status, StepStatus::ok);
    record(r);
  }
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], ContactType::edge_face);
  EXPECT_EQ(seen[1], ContactType::face_face);
  EXPECT_EQ(seen[2], ContactType::edge_face);
  const StepResult& last = w.evaluate();
  EXPECT_NEAR(last.contacts[0].p_W.x(), 0.05, 1e-9);  // the right edge's midpoint
}

TEST(WorldStep, AStepThatWouldJumpTheNearestPointIsResetAndCutAtTheNewContact) {
  // §5.7 directly: pivoting about the contact edge keeps the old nearest point fixed (Eq. 8
  // gives delta_d = 0), yet the full motion would drive the far edge 3 mm into the table.
  const double eps = 1e-4;
  const Vector3 left_edge(-0.05, 0, eps);
  Pose X = test::rotate_about(make({0, 0, 0.05 + eps}), left_edge, Vector3::UnitY(), -0.01);
  World w(table_wall_block(X), WorldParams{}, X);
  w.grasp("block");
  const StepResult& r = w.step(test::rotate_about(X, left_edge, Vector3::UnitY(), 0.04));
  EXPECT_EQ(r.status, StepStatus::stopped_at_contact);
  EXPECT_NEAR(r.fraction, 0.25, 1e-6);
  EXPECT_NEAR(min_exact_distance(w), eps, kStopTol);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::face_face);
}

TEST(WorldStep, NonFiniteCommandsAreRejectedWithoutMotion) {
  World w(table_wall_block(make({0, 0, 0.2})), WorldParams{}, make({0, 0, 0.2}));
  w.grasp("block");
  Pose bad = make({0, 0, 0.1});
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(w.step(bad).status, StepStatus::invalid_command);
  EXPECT_TRUE(w.X_WE().isApprox(make({0, 0, 0.2}), 0.0));
  // In the rotation too (a NaN, an infinity, or entries whose R^T R overflows).
  for (const double entry : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e200}) {
    Pose turned = make({0, 0, 0.2});
    turned.linear()(1, 2) = entry;
    EXPECT_EQ(w.step(turned).status, StepStatus::invalid_command) << entry;
    EXPECT_TRUE(w.X_WE().isApprox(make({0, 0, 0.2}), 0.0)) << entry;
  }
}

TEST(WorldSeparate, AHeldBlockPlacedSlightlyIntoTheTableIsMovedUpJustOutOfIt) {
  // A rollback places the block from sensed data: tilted 0.01 rad about y on the table, one
  // bottom edge 0.5 mm (0.05 m x 0.01) below the top.
  const Pose X0 = make({0, 0, 0.05}, {0, 0.01, 0});
  World w(table_wall_block(X0), WorldParams{}, X0);
  w.grasp("block");
  ASSERT_TRUE(w.evaluate().penetration);
  const double moved = w.separate(0.005);
  // The shortest way out is up (the table's face normal) by the edge's depth plus epsilon, so
  // the edge is then in contact at epsilon (the penetration tolerance added: 1e-9 m).
  const double depth = 0.05 * (std::sin(0.01) + std::cos(0.01)) - 0.05;  // lowest edge below the top
  EXPECT_NEAR(moved, depth + w.params().epsilon_m, 2e-9);
  EXPECT_NEAR(w.X_WE().translation().z() - 0.05, moved, 1e-12);
  EXPECT_FALSE(w.evaluate().penetration);
  EXPECT_NEAR(min_exact_distance(w), w.params().epsilon_m, 2e-9);
  ASSERT_EQ(w.evaluate().contacts.size(), 1u);
  EXPECT_EQ(w.body_name(w.evaluate().contacts[0].f2.object), "table");
  // Now clear: nothing to do.
  EXPECT_EQ(w.separate(0.005), 0.0);
}

TEST(WorldSeparate, ABlockSensedTouchingTheTableAndTheWallEndsInContactWithBoth) {
  // Sensed resting poses touch (d = 0 here; physics leaves a few um of overlap): attached as MO
  // the block must be at epsilon from both supports, in contact with both (pushing needs them).
  const Pose X0 = make({0.40, 0, 0.05});  // bottom on the table top, +x face on the wall (x = 0.45)
  World w(table_wall_block(X0), WorldParams{}, X0);
  w.grasp("block");
  ASSERT_TRUE(w.evaluate().penetration);
  const double eps = w.params().epsilon_m;
  const double moved = w.separate(0.005);
  EXPECT_NEAR(moved, std::sqrt(2.0) * eps, 1e-8);  // eps up and eps back from the wall
  const StepResult& r = w.evaluate();
  EXPECT_FALSE(r.penetration);
  ASSERT_EQ(r.contacts.size(), 2u);
  for (const auto& c : r.contacts) EXPECT_EQ(c.type, ContactType::face_face);
}

TEST(WorldSeparate, NoTranslationWithinTheLimitLeavesTheBlockWhereItWasAndSaysSo) {
  const Pose X0 = make({0, 0, 0.03});  // 2 cm into the table
  World w(table_wall_block(X0), WorldParams{}, X0);
  w.grasp("block");
  EXPECT_LT(w.separate(0.005), 0.0);
  EXPECT_TRUE(w.X_WE().isApprox(X0));
  EXPECT_TRUE(w.evaluate().penetration);
}

TEST(WorldStep, AFarPairIsNotQueriedUntilTheMotionCanReachItAndThenStopsExactlyAtEpsilon) {
  // The block 0.3 m from the wall, moved 1 mm per step: far steps need no narrow-phase query
  // (the pair waits with its certified lower bound), the step that reaches the wall stops at
  // epsilon with the Eq. 9 fraction of that step.
  const Pose X0 = make({0.45 - 0.05 - 0.3, 0, 0.3});  // right face 0.3 m from the wall face
  World w(table_wall_block(X0), WorldParams{}, X0);
  w.grasp("block");
  w.set_monitoring({{"block", "wall"}}, {});
  const double eps = w.params().epsilon_m;
  int far_queries = 0, steps = 0;
  const StepResult* r = nullptr;
  for (; steps < 400; ++steps) {
    r = &w.step(geometry::Displacement{{1e-3, 0, 0}, {0, 0, 0}});
    if (r->status != StepStatus::ok) break;
    // After the first step (the initial evaluation of every pair), while more than 50 mm away.
    if (steps > 0 && w.X_WE().translation().x() < X0.translation().x() + 0.25) far_queries += r->distance_queries;
  }
  ASSERT_EQ(r->status, StepStatus::stopped_at_contact);
  EXPECT_EQ(far_queries, 0);
  EXPECT_EQ(steps, 299);  // 299 full steps leave 1 mm, the 300th stops eps short of it
  EXPECT_NEAR(r->fraction, (1e-3 - eps) / 1e-3, 1e-6);
  EXPECT_NEAR(min_exact_distance(w), eps, kStopTol);
  // Backing away and coming back (the pair parked again, then woken) stops at the same place.
  for (int k = 0; k < 50; ++k) w.step(geometry::Displacement{{-2e-3, 0, 0}, {0, 0, 0}});
  for (int k = 0; k < 150 && w.step(geometry::Displacement{{1e-3, 0, 0}, {0, 0, 0}}).status == StepStatus::ok; ++k) {
  }
  EXPECT_NEAR(min_exact_distance(w), eps, kStopTol);
}

TEST(WorldStep, APairSetAsideWithAnUncertifiedFclAnswerStillStopsExactlyAtEpsilonLater) {
  // The link prisms about 1 cm apart, where FCL's answer misses its certificate: while the pair
  // is beyond the step's reach the world keeps FCL's certified bound and refines nothing; moved
  // 0.1 mm, then 1 mm a step along the nearest-point direction it stops at epsilon as any pair does.
  const test::PrismPair p = test::link_prisms_about_1cm_apart();
  Scene s;
  s.objects.push_back(test::object("post", p.A, p.X_WA));
  s.objects.push_back(test::object("bar", p.B, p.X_WB, false));
  World w(s, WorldParams{}, p.X_WB);
  w.grasp("bar");
  w.set_monitoring({{"bar", "post"}}, {});
  const ExactDistance d0 = exact_convex_distance(p.B, p.X_WB, p.A, p.X_WA);
  // From the bar to the post, in E (the bar's frame: displacements are expressed in E).
  const Vector3 toward = p.X_WB.linear().transpose() * (d0.p_B_W - d0.p_A_W).normalized();
  const StepResult* r = &w.step(geometry::Displacement{1e-4 * toward, {0, 0, 0}});
  ASSERT_EQ(r->status, StepStatus::ok);
  EXPECT_EQ(w.distance_engine().stats().bound_only, 1);
  EXPECT_EQ(w.distance_engine().stats().refined, 0);
  int steps = 0;
  for (; steps < 20 && r->status == StepStatus::ok; ++steps) {
    r = &w.step(geometry::Displacement{1e-3 * toward, {0, 0, 0}});
  }
  ASSERT_EQ(r->status, StepStatus::stopped_at_contact);
  const int bar = w.find_body("bar"), post = w.find_body("post");
  const ExactDistance d1 =
      exact_convex_distance(w.body_shape(bar), w.body_pose(bar), w.body_shape(post), w.body_pose(post));
  EXPECT_NEAR(d1.distance_m, w.params().epsilon_m, kStopTol);
}

TEST(WorldRelocate, ATeleportOfAParkedPairIntoContactFindsTheContactsEvaluateFinds) {
  const Pose X0 = make({0, 0, 0.35});  // 0.3 m above the table
  World w(table_wall_block(X0), WorldParams{}, X0);
  w.grasp("block");
  for (int k = 0; k < 5; ++k) w.step(geometry::Displacement{{1e-3, 0, 0}, {0, 0, 0}});  // pairs parked
  // Straight down to rest at epsilon on the table (top face z = 0): 0.3 m in one teleport.
  const double eps = w.params().epsilon_m;
  const Pose X_rest = make({w.X_WE().translation().x(), 0, 0.05 + eps});
  const StepResult relocated = w.relocate(X_rest, {});
  ASSERT_EQ(relocated.contacts.size(), 1u);
  EXPECT_EQ(relocated.contacts[0].type, ContactType::face_face);
  EXPECT_EQ(w.body_name(relocated.contacts[0].f2.object), "table");
  EXPECT_FALSE(relocated.penetration);
  const StepResult& evaluated = w.evaluate();
  ASSERT_EQ(evaluated.contacts.size(), 1u);
  EXPECT_EQ(evaluated.contacts[0].type, relocated.contacts[0].type);
  // Relocating into the table is reported as penetration, like evaluate() would.
  EXPECT_TRUE(w.relocate(make({X_rest.translation().x(), 0, 0.04}), {}).penetration);  // 10 mm in
  EXPECT_THROW(w.relocate(X_rest, {Pose::Identity()}), std::invalid_argument);
}

// Two moving bodies (a held block on E, a stand-in arm link on its own frame): an unwanted pair
// checked with both moving, so that approaching each other counts both motions.
struct TwoMovers {
  World w;
  World::FrameId link_frame;
  explicit TwoMovers(bool pair_wanted)
      : w(table_wall_block(make({0, 0, 0.3})), WorldParams{}, make({0, 0, 0.3})) {
    w.grasp("block");  // block faces at x = +-0.05
    link_frame = w.add_frame("link_frame", make({0.2, 0, 0.3}));  // link faces at x = 0.15, 0.25
    w.add_moving_body("link", link_frame, Pose::Identity(), {Polyhedron::box({0.1, 0.1, 0.1})});
    const std::vector<NamePair> pair{{"link", "block"}};
    w.set_monitoring(pair_wanted ? pair : std::vector<NamePair>{},
                     pair_wanted ? std::vector<NamePair>{} : pair);
  }
  double gap() const {  // exact, independent of the World's certified path
    const int a = w.find_body("link"), b = w.find_body("block");
    return exact_convex_distance(w.body_shape(a), w.body_pose(a), w.body_shape(b), w.body_pose(b)).distance_m;
  }
};

TEST(WorldMovingPairs, BodiesClosingTheGapFromBothSidesAreRefusedWhenTheirMotionsTogetherCollide) {
  TwoMovers m(false);
  // Gap 0.1 m: each moving 0.04 m towards the other leaves 0.02 m; each of these motions alone
  // would be allowed, and so are both together.
  const StepResult& ok = m.w.step(make({0.04, 0, 0.3}), {make({0.16, 0, 0.3})});
  EXPECT_EQ(ok.status, StepStatus::ok);
  EXPECT_NEAR(m.gap(), 0.02, 1e-12);
  // Now 0.02 m apart: 0.015 m each way would leave -0.01 m. Only the sum of both motions
  // collides; the step is refused naming both, nothing moves.
  const Pose X_WE = m.w.X_WE(), X_WL = m.w.frame_pose(m.link_frame);
  const StepResult& r = m.w.step(make({0.055, 0, 0.3}), {make({0.145, 0, 0.3})});
  EXPECT_EQ(r.status, StepStatus::refused_unwanted_collision);
  EXPECT_EQ(r.blocking_1, "link");
  EXPECT_EQ(r.blocking_2, "block");
  EXPECT_TRUE(m.w.X_WE().isApprox(X_WE, 0.0));
  EXPECT_TRUE(m.w.frame_pose(m.link_frame).isApprox(X_WL, 0.0));
  // Moving together (same translation) keeps the gap: allowed however far.
  const StepResult& along = m.w.step(make({0.14, 0, 0.3}), {make({0.26, 0, 0.3})});
  EXPECT_EQ(along.status, StepStatus::ok);
  EXPECT_NEAR(m.gap(), 0.02, 1e-12);
}

TEST(WorldMovingPairs, ALinkTurningIntoTheHeldBlockIsRefusedBeforeItsCornerReachesTheBlock) {
  TwoMovers m(false);
  // The link turns about its own far edge (x = 0.25, z = 0.25): its near top corner swings down
  // and in; the block moves 0.09 m towards it at the same time. Alone, the turn clears.
  auto turned = [](double angle) {
    const Pose X_pivot = make({0.25, 0, 0.25});
    return Pose(X_pivot * make({0, 0, 0}, {0, angle, 0}) * X_pivot.inverse() * make({0.2, 0, 0.3}));
  };
  const StepResult& r = m.w.step(make({0.09, 0, 0.3}), {turned(-0.6)});
  EXPECT_EQ(r.status, StepStatus::refused_unwanted_collision);
  EXPECT_FALSE(r.penetration);
  const StepResult& alone = m.w.step(make({0, 0, 0.3}), {turned(-0.6)});
  EXPECT_EQ(alone.status, StepStatus::ok);
  EXPECT_FALSE(alone.penetration);
  EXPECT_GT(m.gap(), m.w.params().unwanted_epsilon_m);
}

TEST(WorldMovingPairs, FarApartMovingBodiesAreNotQueriedUntilTheyCanMeetAndAreThenRefusedBeforeTouching) {
  // The link 0.3 m from the block; both close in by 1 mm per step (2 mm together).
  TwoMovers m(false);
  m.w.step(make({0, 0, 0.3}), {make({0.5, 0, 0.3})});  // link faces at x = 0.45, 0.55
  int far_queries = 0;
  double x_E = 0, x_L = 0.5;
  const StepResult* r = nullptr;
  for (int k = 0; k < 400; ++k) {
    x_E += 1e-3, x_L -= 1e-3;
    r = &m.w.step(make({x_E, 0, 0.3}), {make({x_L, 0, 0.3})});
    if (r->status != StepStatus::ok) break;
    if (m.gap() > 0.05) far_queries += r->distance_queries;
    ASSERT_GT(m.gap(), m.w.params().unwanted_epsilon_m);
  }
  EXPECT_EQ(far_queries, 0);
  ASSERT_EQ(r->status, StepStatus::refused_unwanted_collision);
  // Refused on the step that would have closed the last 2 mm past the envelope.
  EXPECT_LE(m.gap(), 2e-3 + m.w.params().unwanted_epsilon_m + 1e-12);
}

TEST(WorldMovingPairs, TheWaitingHeapsStaySmallWhenOneBodyOfAMovingPairNeverMoves) {
  // The link's frame is a moving frame that stays put (like the pedestal's); the block dithers
  // +-5 mm 0.1 m away, so their pair wakes (through the block's heap) and parks again every few
  // steps. Its entry in the link's heap is then stale, and the link's travel never reaches it:
  // without clean-up that heap would gain one entry per cycle (4000 here, one per step).
  TwoMovers m(false);
  const Pose X_link = m.w.frame_pose(m.link_frame);
  for (int k = 0; k < 4000; ++k) {
    const StepResult& r = m.w.step(make({k % 2 == 0 ? 0.005 : -0.005, 0, 0.3}), {X_link});
    ASSERT_EQ(r.status, StepStatus::ok) << k;
  }
  EXPECT_LT(m.w.parked_entries(), 2 * 64u + 8u) << "heaps are cleaned at 64 entries, then at twice the live ones";
}

TEST(WorldMovingPairs, AWantedPairOfTwoMovingBodiesAndBodiesOnOneFrameAreNotChecked) {
  // Wanted: e.g. the fingers and the object they hold; contacts are against the environment.
  TwoMovers m(true);
  const StepResult& r = m.w.step(make({0.06, 0, 0.3}), {make({0.14, 0, 0.3})});
  EXPECT_EQ(r.status, StepStatus::ok);
  EXPECT_TRUE(r.contacts.empty());
  // Two bodies riding on E never move relative to each other: an unwanted pair of them is
  // inactive (it would otherwise freeze every motion of a grasped object touching the palm).
  World w(table_wall_block(make({0, 0, 0.3})), WorldParams{}, make({0, 0, 0.3}));
  w.grasp("block");
  w.add_moving_body("palm", World::kEndEffector, make({0, 0, 0.1}), {Polyhedron::box({0.1, 0.1, 0.1})});
  w.set_monitoring({{"block", "table"}}, {{"palm", "block"}});
  EXPECT_EQ(w.step(make({0.1, 0, 0.2})).status, StepStatus::ok);
}

TEST(WorldMonitoring, UnknownNamesInTheCollisionListsAreRejected) {
  World w(table_wall_block(make({0, 0, 0.2})), WorldParams{}, make({0, 0, 0.2}));
  try {
    w.set_monitoring({{"block", "tabel"}}, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'tabel' in the wanted collision list"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleprog::world
