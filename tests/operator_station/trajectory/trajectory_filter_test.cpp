#include "operator_station/trajectory/trajectory_filter.h"

#include "common/geometry/rpy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace teleprog::trajectory {
namespace {

using geometry::Vector3;

GeneralizedPosition at(double x, double y = 0, double z = 0) { return {Vector3(x, y, z), Vector3::Zero()}; }

// Every sample lies strictly inside the tunnel of the segment between the kept points around it.
void expect_inside_tunnel(const std::vector<GeneralizedPosition>& p, const std::vector<std::size_t>& kept,
                          const TunnelParams& params) {
  ASSERT_GE(kept.size(), 2u);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), p.size() - 1);
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
    ASSERT_LT(kept[k], kept[k + 1]);
    for (std::size_t i = kept[k]; i <= kept[k + 1]; ++i) {
      EXPECT_LT(closeness(p[kept[k]], p[kept[k + 1]], p[i], params), 1.0) << "sample " << i;
    }
  }
}

TEST(ClosenessTest, MeasuresDistanceToTheSegmentInTunnelRadii) {
  TunnelParams params;
  params.eps_t_m = 0.01;
  params.eps_r_rad = 0.1;
  // 5 mm off a 1 m segment: half the translational radius.
  EXPECT_NEAR(closeness(at(0), at(1), at(0.5, 0.005), params), 0.5, 1e-12);
  // Beyond the end the closest point is the endpoint.
  EXPECT_NEAR(closeness(at(0), at(1), at(1.02), params), 2.0, 1e-12);
  // Rotation dominates when it is the larger ratio.
  GeneralizedPosition q = at(0.5);
  q.r = Vector3(0, 0, 0.05);
  EXPECT_NEAR(closeness(at(0), at(1), q, params), 0.5, 1e-12);
  q.r = Vector3(0, 0, 0.2);
  EXPECT_NEAR(closeness(at(0), at(1), q, params), 2.0, 1e-12);
}

TEST(ClosenessTest, IgnoresConstrainedDof) {
  TunnelParams params;
  params.eps_t_m = 0.01;
  params.free_dof = {true, true, false, false, false, false};  // sliding on a z-normal plane
  GeneralizedPosition q = at(0.5, 0.0, 0.5);
  q.r = Vector3(1, 1, 1);
  EXPECT_NEAR(closeness(at(0), at(1), q, params), 0.0, 1e-12);
}

TEST(TrajectoryFilter, AStraightNoisyLineBecomesOneSegment) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> noise(-0.0005, 0.0005);
  std::vector<GeneralizedPosition> p;
  for (int i = 0; i <= 300; ++i) p.push_back(at(i * 0.001, noise(rng), noise(rng)));
  TunnelParams params;
  params.eps_t_m = 0.002;
  const auto kept = filter(p, params);
  EXPECT_EQ(kept, (std::vector<std::size_t>{0, 300}));
}

TEST(TrajectoryFilter, AnLShapedPathKeepsItsCorner) {
  std::vector<GeneralizedPosition> p;
  for (int i = 0; i <= 100; ++i) p.push_back(at(i * 0.001));
  for (int i = 1; i <= 100; ++i) p.push_back(at(0.1, i * 0.001));
  TunnelParams params;
  params.eps_t_m = 0.001;
  for (Subdivision method : {Subdivision::kBinary, Subdivision::kFarthest}) {
    params.subdivision = method;
    const auto kept = filter(p, params);
    expect_inside_tunnel(p, kept, params);
    EXPECT_LE(kept.size(), 6u);
  }
  params.subdivision = Subdivision::kFarthest;
  EXPECT_EQ(filter(p, params), (std::vector<std::size_t>{0, 100, 200}));
}

TEST(TrajectoryFilter, BinarySubdivisionCutsAtMaxOfMidpointAndFirstFailure) {
  // Samples 0..10 on the x axis 1 cm apart, except an outlier at 8 (5 cm off). Worked by hand
  // with j = max((i1 + i2) / 2, i), i the first sample failing Eq. 30:
  //   Seg(0,10): first failure 8 -> j = max(5, 8) = 8
  //   Seg(0,8):  the chord leans towards 8, sample 1 fails -> j = max(4, 1) = 4; Seg(0,4) passes
  //   Seg(4,8):  sample 5 fails -> j = max(6, 5) = 6; Seg(4,6) passes
  //   Seg(6,8):  sample 7 fails -> j = 7; Seg(8,10): sample 9 fails -> j = 9
  std::vector<GeneralizedPosition> p;
  for (int i = 0; i <= 10; ++i) p.push_back(at(i * 0.01));
  p[8].t.y() = 0.05;
  TunnelParams params;
  params.eps_t_m = 0.001;
  const auto kept = filter(p, params);
  EXPECT_EQ(kept, (std::vector<std::size_t>{0, 4, 6, 7, 8, 9, 10}));
  expect_inside_tunnel(p, kept, params);
  // The farthest-point variant cuts at the outlier itself, then needs only its neighbours.
  params.subdivision = Subdivision::kFarthest;
  EXPECT_EQ(filter(p, params), (std::vector<std::size_t>{0, 7, 8, 9, 10}));
}

TEST(TrajectoryFilter, TunnelPropertyHoldsOnSeededRandomTrajectories) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> step(0.0, 0.002);
  std::normal_distribution<double> turn(0.0, 0.01);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<GeneralizedPosition> p{at(0)};
    for (int i = 0; i < 400; ++i) {
      GeneralizedPosition next = p.back();
      next.t += Vector3(0.001 + step(rng), step(rng), step(rng));
      next.r += Vector3(turn(rng), turn(rng), turn(rng));
      p.push_back(next);
    }
    TunnelParams params;
    params.eps_t_m = 0.003;
    params.eps_r_rad = 0.05;
    params.subdivision = trial % 2 == 0 ? Subdivision::kBinary : Subdivision::kFarthest;
    const auto kept = filter(p, params);
    expect_inside_tunnel(p, kept, params);
    EXPECT_LT(kept.size(), p.size() / 2) << "the filter must compress";
  }
}

TEST(TrajectoryFilter, ShortInputsAreReturnedWhole) {
  TunnelParams params;
  EXPECT_TRUE(filter({}, params).empty());
  EXPECT_EQ(filter({at(0)}, params), (std::vector<std::size_t>{0}));
  EXPECT_EQ(filter({at(0), at(1)}, params), (std::vector<std::size_t>{0, 1}));
}

TEST(TrajectoryFilter, RejectsBadParametersAndNonFiniteSamplesSayingWhich) {
  TunnelParams params;
  params.eps_t_m = 0;
  try {
    filter({at(0), at(1), at(2)}, params);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "trajectory filter: eps_t_m must be > 0, got 0.000000");
  }
  params = TunnelParams{};
  std::vector<GeneralizedPosition> p{at(0), at(NAN), at(2)};
  try {
    filter(p, params);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "trajectory filter: sample 1 is not finite");
  }
}

TEST(ToGeneralized, OrientationIsRelativeToTheFirstSample) {
  const auto X0 = geometry::make_pose_rpy(Vector3(0, 0, 0), Vector3(0.3, -1.2, 2.9));
  const auto X1 = X0 * geometry::make_pose_rpy(Vector3(0.1, 0, 0), Vector3(0, 0, 0.2));
  const auto g = to_generalized({X0, X1});
  EXPECT_TRUE(g[0].r.isZero(1e-12));
  EXPECT_TRUE(g[1].r.isApprox(Vector3(0, 0, 0.2), 1e-12));
  EXPECT_TRUE(g[1].t.isApprox(X1.translation(), 1e-12));
}

}  // namespace
}  // namespace teleprog::trajectory
