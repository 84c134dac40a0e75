// Rendered constraint force (virtual coupling) and the baseline laws of Eq. 31.
#include "operator_station/master/haptics.h"

#include <gtest/gtest.h>

namespace teleprog::master {
namespace {

TEST(VirtualCoupling, PullsTheHandleTowardsTheProxy) {
  CouplingParams p;
  const Pose cmd = geometry::make_pose(geometry::Matrix3::Identity(), Vector3(0, 0, -0.002));
  const Pose proxy = Pose::Identity();
  const Wrench w = coupling_wrench(cmd, proxy, p);
  EXPECT_NEAR((w.f - Vector3(0, 0, 2000 * 0.002)).norm(), 0, 1e-12);
  EXPECT_TRUE(w.tau.isZero(1e-15));
  Pose rot = Pose::Identity();
  rot.linear() = Eigen::AngleAxisd(0.01, Vector3::UnitX()).toRotationMatrix();
  const Wrench t = coupling_wrench(rot, proxy, p);
  EXPECT_NEAR((t.tau - Vector3(-20 * 0.01, 0, 0)).norm(), 0, 1e-12);
}

TEST(VirtualCoupling, SaturatesAtTheDeviceLimits) {
  CouplingParams p;
  const Pose cmd = geometry::make_pose(geometry::Matrix3::Identity(), Vector3(1, 0, 0));
  EXPECT_NEAR(coupling_wrench(cmd, Pose::Identity(), p).f.norm(), p.max_force_N, 1e-12);
}

TEST(BaselineLaws, Equation31InverseLinearAndInverseSquare) {
  RepulsionParams p;
  const Vector3 v(0, 0, -2);  // towards the obstacle below (not unit: normalised)
  EXPECT_NEAR((baseline_force(RepulsionLaw::inverse_linear, 0.005, v, p) - Vector3(0, 0, 1e-3 / 0.005)).norm(), 0, 1e-12);
  EXPECT_NEAR((baseline_force(RepulsionLaw::inverse_square, 0.008, v, p) - Vector3(0, 0, 1e-3 / 6.4e-5)).norm(), 0, 1e-9);
  EXPECT_TRUE(baseline_force(RepulsionLaw::inverse_linear, 0.02, v, p).isZero(0));  // out of range
  EXPECT_NEAR(baseline_force(RepulsionLaw::inverse_square, 1e-6, v, p).norm(), p.max_force_N, 1e-12);
}

}  // namespace
}  // namespace teleprog::master
