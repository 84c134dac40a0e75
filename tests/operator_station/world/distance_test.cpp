// Certified FCL distance and our GJK against the exact feature-based reference, on seeded random
// poses, including near-contact configurations where FCL's libccd solver is known to overestimate.
#include "operator_station/world/distance.h"
#include "operator_station/world/gjk.h"
#include "test_shapes.h"

#include <gtest/gtest.h>

namespace teleprog::world {
namespace {

using test::random_convex;
using test::random_pose;

// Tolerance: 1e-9 m. The engine certifies its answer to 1e-10 m (upper minus lower bound); the
// reference enumerates feature pairs in double precision (error ~1e-15 m at these sizes).
constexpr double kTol = 1e-9;

TEST(Distance, CertifiedFclMatchesExactReferenceOnSeededRandomPoses) {
  std::mt19937 rng(20261214);
  DistanceEngine engine;
  int separated = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Polyhedron A = random_convex(rng, 30, 0.1), B = random_convex(rng, 30, 0.1);
    const int a = engine.add_shape(A), b = engine.add_shape(B);
    const Pose XA = random_pose(rng, 0.3), XB = random_pose(rng, 0.3);
    const ExactDistance ref = exact_convex_distance(A, XA, B, XB);
    const PairDistance d = engine.distance(a, XA, b, XB, nullptr);
    if (ref.overlapping) {
      EXPECT_TRUE(d.overlapping || d.distance_m < kTol) << "trial " << trial;
      continue;
    }
    ++separated;
    EXPECT_NEAR(d.distance_m, ref.distance_m, kTol) << "trial " << trial;
    EXPECT_LE(d.lower_bound_m, ref.distance_m + 1e-12);
    EXPECT_NEAR((d.p_B_W - d.p_A_W).norm(), d.distance_m, 1e-12);
  }
  EXPECT_GT(separated, 100);  // the poses must exercise the separated case
}

TEST(Distance, NearContactDistancesAreExactToANanometre) {
  // Place B at a random small gap (0 .. 1 mm) from A along a random direction: the regime where
  // contact at epsilon is decided.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> gap(1e-7, 1e-3);
  DistanceEngine engine;
  for (int trial = 0; trial < 300; ++trial) {
    const Polyhedron A = random_convex(rng, 40, 0.1), B = random_convex(rng, 40, 0.1);
    const int a = engine.add_shape(A), b = engine.add_shape(B);
    const Pose XA = random_pose(rng, 0.1);
    Pose XB = random_pose(rng, 0.1);
    // Move B to touch A along the centre line, then back off by the gap.
    const ExactDistance first = exact_convex_distance(A, XA, B, XB);
    if (first.overlapping) {
      XB.translation() += (XB.translation() - XA.translation()).normalized() * 0.5;
    }
    const ExactDistance far = exact_convex_distance(A, XA, B, XB);
    const Vector3 dir = (far.p_A_W - far.p_B_W).normalized();
    XB.translation() += dir * (far.distance_m - gap(rng));
    const ExactDistance ref = exact_convex_distance(A, XA, B, XB);
    const PairDistance d = engine.distance(a, XA, b, XB, nullptr);
    ASSERT_FALSE(ref.overlapping);
    EXPECT_NEAR(d.distance_m, ref.distance_m, kTol) << "trial " << trial;
  }
}

TEST(Distance, OurGjkMatchesReferenceAndItsBoundsBracketTheTruth) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 300; ++trial) {
    const Polyhedron A = random_convex(rng, 25, 0.1), B = random_convex(rng, 25, 0.1);
    const Pose XA = random_pose(rng, 0.3), XB = random_pose(rng, 0.3);
    const ExactDistance ref = exact_convex_distance(A, XA, B, XB);
    const GjkResult g = gjk_distance(A, XA, B, XB);
    if (ref.overlapping) {
      EXPECT_TRUE(g.overlapping || g.distance_m < kTol);
      continue;
    }
    EXPECT_NEAR(g.distance_m, ref.distance_m, kTol) << "trial " << trial;
    EXPECT_LE(g.lower_bound_m, ref.distance_m + 1e-12);
    EXPECT_GE(g.distance_m, ref.distance_m - 1e-12);
  }
}

TEST(Distance, WarmStartGivesTheSameAnswerAsAColdStartAlongAMotion) {
  std::mt19937 rng(5);
  const Polyhedron A = random_convex(rng, 200, 0.1), B = random_convex(rng, 200, 0.1);
  DistanceEngine engine;
  const int a = engine.add_shape(A), b = engine.add_shape(B);
  GjkWarmStart warm;
  Pose XB = test::make({0.35, 0, 0});
  for (int i = 0; i < 50; ++i) {
    XB = test::rotate_about(XB, Vector3::Zero(), Vector3(0.3, 1, 0.2), 0.01);
    const PairDistance w = engine.distance(a, Pose::Identity(), b, XB, &warm);
    const PairDistance c = engine.distance(a, Pose::Identity(), b, XB, nullptr);
    EXPECT_NEAR(w.distance_m, c.distance_m, kTol);
  }
}

TEST(Distance, AFarPairBeyondTheCallersReachGetsItsCertifiedBoundInsteadOfARefinement) {
  // Two 12-sided link prisms about 1 cm apart, as the real-PUMA benchmark has them: FCL's answer
  // misses the 1e-10 m certificate there by ~1e-9 m. A caller that only needs to know the pair
  // is beyond exact_below_m gets the certified bound, unrefined; one that asks for more, on the
  // same pair, gets the refined distance as before. B turns about a line parallel to its axis in
  // small steps so that the case does not hang on one pose.
  const test::PrismPair pair = test::link_prisms_about_1cm_apart();
  const Polyhedron &A = pair.A, &B = pair.B;
  const Pose &XA = pair.X_WA, &XB0 = pair.X_WB;
  DistanceEngine engine;
  const int a = engine.add_shape(A), b = engine.add_shape(B);
  int bounds_only = 0;
  for (int k = -10; k <= 10; ++k) {
    const Pose XB = XB0 * Pose(Eigen::AngleAxisd(1e-3 * k, Vector3::UnitY()));
    const ExactDistance ref = exact_convex_distance(A, XA, B, XB);
    ASSERT_FALSE(ref.overlapping);
    const double reach_m = 0.5 * ref.distance_m;  // the caller needs exact distances below this
    const PairDistance far = engine.distance(a, XA, b, XB, nullptr, reach_m);
    const PairDistance full = engine.distance(a, XA, b, XB, nullptr);
    EXPECT_FALSE(full.bound_only);
    EXPECT_NEAR(full.distance_m, ref.distance_m, kTol) << "step " << k;
    EXPECT_LE(far.lower_bound_m, ref.distance_m + 1e-12) << "step " << k;
    if (far.bound_only) {
      ++bounds_only;
      EXPECT_GT(far.lower_bound_m, reach_m) << "step " << k;
      EXPECT_TRUE(full.refined) << "step " << k;  // only an uncertified answer is set aside
    } else {
      EXPECT_NEAR(far.distance_m, ref.distance_m, kTol) << "step " << k;
    }
    // Beyond the true distance nothing can be set aside: the answer is exact.
    const PairDistance near = engine.distance(a, XA, b, XB, nullptr, ref.distance_m + 1e-12);
    EXPECT_FALSE(near.bound_only) << "step " << k;
    EXPECT_NEAR(near.distance_m, ref.distance_m, kTol) << "step " << k;
  }
  EXPECT_GT(bounds_only, 0);  // the case must be exercised
  EXPECT_EQ(engine.stats().bound_only, bounds_only);
}

TEST(Distance, FclNearestPointsAreInTheWorldFrame) {
  // Two unit boxes 0.5 m apart along x, both rotated about x (their x faces stay put): the
  // nearest points must be on the facing faces, in W.
  DistanceEngine engine;
  const int a = engine.add_shape(Polyhedron::box({1, 1, 1}));
  const int b = engine.add_shape(Polyhedron::box({1, 1, 1}));
  const Pose XA = test::make({0, 0, 0}, {0.3, 0.0, 0.0});
  const Pose XB = test::make({1.5, 0.2, 0.1}, {-0.2, 0.0, 0.0});
  Vector3 pa, pb;
  const double d = engine.bare_fcl_distance(a, XA, b, XB, &pa, &pb);
  EXPECT_NEAR(d, 0.5, 1e-9);
  EXPECT_NEAR(pa.x(), 0.5, 1e-9);
  EXPECT_NEAR(pb.x(), 1.0, 1e-9);
}

TEST(Distance, OverlappingPiecesAreReportedAsOverlapping) {
  DistanceEngine engine;
  const int a = engine.add_shape(Polyhedron::box({1, 1, 1}));
  const int b = engine.add_shape(Polyhedron::box({1, 1, 1}));
  const PairDistance d = engine.distance(a, Pose::Identity(), b, test::make({0.5, 0.3, 0}), nullptr);
  EXPECT_TRUE(d.overlapping);
  EXPECT_EQ(d.distance_m, 0.0);
}

}  // namespace
}  // namespace teleprog::world
