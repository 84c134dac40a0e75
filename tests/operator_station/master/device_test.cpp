// §4.3 / §10.2 master device model and the three reindexing schemes.
#include "operator_station/master/device.h"

#include <gtest/gtest.h>

#include <cmath>

namespace teleprog::master {
namespace {

const Displacement kStepX{Vector3(0.005, 0, 0), Vector3::Zero()};

TEST(MasterDevice, WorkspaceMarginAndMeasureAreOneAtHomeAndZeroAtTheEdge) {
  DeviceParams p;
  MasterDevice dev(p);
  EXPECT_DOUBLE_EQ(dev.workspace_margin(dev.X_BM()), 1.0);
  EXPECT_DOUBLE_EQ(dev.measure(), 1.0);
  const Pose edge = geometry::make_pose(geometry::Matrix3::Identity(), Vector3(0.15, 0, 0));
  EXPECT_NEAR(dev.workspace_margin(edge), 0.0, 1e-15);
  p.spherical_workspace = true;
  MasterDevice sph(p);
  EXPECT_NEAR(sph.workspace_margin(geometry::make_pose(geometry::Matrix3::Identity(), Vector3(0.09, 0.12, 0))), 0.0, 1e-15);
}

TEST(MasterDevice, AdmissibleMotionStopsAtTheWorkspaceBoundary) {
  MasterDevice dev(DeviceParams{});
  for (int k = 0; k < 40; ++k) dev.backdrive(dev.admissible(kStepX));
  EXPECT_NEAR(dev.X_BM().translation().x(), 0.15, 1e-9);
  EXPECT_GE(dev.workspace_margin(dev.X_BM()), 0.0);
}

TEST(MasterDevice, ManualClutchDecouplesAndRecouples) {
  MasterDevice dev(DeviceParams{});
  EXPECT_TRUE(dev.coupled());
  dev.set_clutch(true);
  EXPECT_EQ(dev.state(), DeviceState::clutched);
  EXPECT_FALSE(dev.coupled());
  dev.move_decoupled({Vector3(-0.02, 0, 0), Vector3::Zero()});
  EXPECT_NEAR(dev.X_BM().translation().x(), -0.02, 1e-15);
  dev.set_clutch(false);
  EXPECT_TRUE(dev.coupled());
}

TEST(MasterDevice, DriftBackFollowsTheExponentialLaw) {
  DeviceParams p;
  p.scheme = ReindexScheme::drift_back;
  MasterDevice dev(p);
  dev.backdrive({Vector3(0.1, 0, 0), Vector3::Zero()});
  const double dt = 0.001;
  const double d0 = 0.1;
  const DeviceUpdate u = dev.update(dt);
  const double expected = p.drift_v0_m_per_s * (std::exp(d0 / p.drift_length_m) - 1) * dt;
  EXPECT_NEAR(u.decoupled_M.t.norm(), expected, 1e-15);
  EXPECT_NEAR(dev.X_BM().translation().x(), d0 - expected, 1e-15);
  // Farther away drifts faster (exponential, not linear).
  MasterDevice far(p);
  far.backdrive({Vector3(0.14, 0, 0), Vector3::Zero()});
  EXPECT_GT(far.update(dt).decoupled_M.t.norm() / 0.14, expected / d0);
  // Over time it goes home.
  for (int k = 0; k < 200000 && dev.X_BM().translation().norm() > 1e-4; ++k) dev.update(dt);
  EXPECT_LT(dev.X_BM().translation().norm(), 1e-4);
}

TEST(MasterDevice, AutomaticReindexingAlertsReturnsHomeAndResumes) {
  DeviceParams p;
  p.scheme = ReindexScheme::automatic;
  MasterDevice dev(p);
  const double dt = 0.001;
  bool alert = false;
  int k = 0;
  for (; k < 1000 && !alert; ++k) {
    dev.backdrive(dev.admissible(kStepX));
    alert = dev.update(dt).alert;
  }
  ASSERT_TRUE(alert);
  EXPECT_LT(dev.measure(), p.alert_measure + 0.05);
  EXPECT_EQ(dev.state(), DeviceState::returning);
  bool resumed = false;
  for (int j = 0; j < 10000 && !resumed; ++j) {
    const DeviceUpdate u = dev.update(dt);
    EXPECT_LE(u.decoupled_M.t.norm(), p.return_speed_m_per_s * dt + 1e-15);
    resumed = u.resumed;
  }
  ASSERT_TRUE(resumed);
  EXPECT_TRUE(dev.coupled());
  EXPECT_TRUE(dev.X_BM().isApprox(p.X_BM_home, 1e-12));
}

TEST(MasterDevice, AutomaticReindexingAlsoWatchesTheSingularityMeasure) {
  DeviceParams p;
  p.scheme = ReindexScheme::automatic;
  // A wrist singularity surrogate: the handle's z axis aligned with the base x axis.
  p.singularity_measure = [](const Pose& X) { return 1.0 - std::abs(X.linear().col(2).x()); };
  MasterDevice dev(p);
  bool alert = false;
  for (int k = 0; k < 200 && !alert; ++k) {
    dev.backdrive({Vector3::Zero(), Vector3(0, 0.01, 0)});
    alert = dev.update(0.001).alert;
  }
  EXPECT_TRUE(alert);
  EXPECT_LT(dev.measure(), p.alert_measure);
}

TEST(DeviceParams, RejectsNonPositiveSizesNamingTheField) {
  DeviceParams p;
  p.radius_m = 0;
  try {
    MasterDevice dev(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace teleprog::master
