// §4.3 master input: (f, τ) -> Δd pipeline, handle/end-effector mapping, workspace scaling,
// input sources.
#include "operator_station/master/input.h"
#include "operator_station/master/source.h"

#include "common/geometry/rpy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace teleprog::master {
namespace {

InputParams no_smoothing() {
  InputParams p;
  p.smoothing_time_constant_s = 0;
  return p;
}

TEST(InputPipeline, ForcesInsideTheDeadbandGiveNoMotion) {
  InputPipeline pipe(no_smoothing());
  const Displacement d = pipe.step({Vector3(0.3, -0.2, 0.1), Vector3(0.01, 0, 0)}, 0.001);
  EXPECT_TRUE(d.is_zero());
}

TEST(InputPipeline, GainTimesForceBeyondTheDeadbandTimesPeriod) {
  InputParams p = no_smoothing();
  InputPipeline pipe(p);
  const double dt = 1.0 / 30;
  const Displacement d = pipe.step({Vector3(0, 0, -3.5), Vector3(0, 0, 0.12)}, dt);
  // |f| = 3.5 N, deadband 0.5 N: 3 N * 0.01 m/s/N * dt downwards.
  EXPECT_NEAR((d.t - Vector3(0, 0, -3.0 * 0.01 * dt)).norm(), 0, 1e-15);
  // τ: (0.12 - 0.02) N m * 1 rad/s/(N m) * dt about z; RPY of a z rotation is (0, 0, θ).
  EXPECT_NEAR((d.r - Vector3(0, 0, 0.1 * dt)).norm(), 0, 1e-15);
}

TEST(InputPipeline, SaturatesSpeedAndAngularSpeed) {
  InputPipeline pipe(no_smoothing());
  const double dt = 0.01;
  const Displacement d = pipe.step({Vector3(1000, 0, 0), Vector3(0, 50, 0)}, dt);
  EXPECT_NEAR(d.t.norm(), 0.1 * dt, 1e-15);
  EXPECT_NEAR(d.r.norm(), 1.0 * dt, 1e-12);
}

TEST(InputPipeline, SmoothingIsAFirstOrderLag) {
  InputParams p;
  p.smoothing_time_constant_s = 0.05;
  InputPipeline pipe(p);
  const double dt = 0.001;
  const Wrench w{Vector3(1.5, 0, 0), Vector3::Zero()};  // 1 N beyond deadband -> 0.01 m/s
  double v = 0;
  for (int k = 1; k <= 200; ++k) {
    v = pipe.step(w, dt).t.x() / dt;
    const double expected = 0.01 * (1 - std::exp(-k * dt / 0.05));
    ASSERT_NEAR(v, expected, 1e-12) << k;
  }
  // Non-finite input resets: no motion, and the lag restarts from zero.
  EXPECT_TRUE(pipe.step({Vector3(NAN, 0, 0), Vector3::Zero()}, dt).is_zero());
  EXPECT_NEAR(pipe.step(w, dt).t.x() / dt, 0.01 * (1 - std::exp(-dt / 0.05)), 1e-12);
}

TEST(InputParams, RejectsNegativeValuesNamingTheField) {
  InputParams p;
  p.max_speed_m_per_s = -1;
  try {
    InputPipeline pipe(p);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_speed_m_per_s"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos);
  }
}

TEST(HandleMapping, MatchesTheRigidMotionOfTheHandleSeenFromTheEndEffector) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 0.3);
  for (int i = 0; i < 50; ++i) {
    const Pose X_MH = geometry::make_pose_rpy(Vector3(g(rng), g(rng), g(rng)), Vector3(g(rng), g(rng), g(rng)));
    const Pose X_BM = geometry::make_pose_rpy(Vector3(g(rng), g(rng), g(rng)), Vector3(g(rng), g(rng), g(rng)));
    const Displacement d_H{Vector3(g(rng), g(rng), g(rng)) * 0.01, Vector3(g(rng), g(rng), g(rng)) * 0.05};
    // Moving M by Δd_M must move H (rigidly attached) by Δd_H.
    const Displacement d_M = handle_to_end_effector(d_H, X_MH);
    const Pose H_after_via_M = geometry::apply(X_BM, d_M) * X_MH;
    const Pose H_after = geometry::apply(X_BM * X_MH, d_H);
    EXPECT_TRUE(H_after_via_M.isApprox(H_after, 1e-12));
    const Displacement back = end_effector_to_handle(d_M, X_MH);
    EXPECT_TRUE(geometry::to_pose(back).isApprox(geometry::to_pose(d_H), 1e-12));
  }
}

TEST(WorkspaceScaling, ScalesTranslationsNotRotationsAndKeepsAccumulatedPosesInCorrespondence) {
  WorkspaceScaling s;
  s.translation_scale = 2.5;
  s.R_EH = geometry::rpy_to_matrix(Vector3(0, 0, M_PI / 2));
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0, 0.05);
  Pose X_H = Pose::Identity(), X_E = Pose::Identity();
  for (int k = 0; k < 200; ++k) {
    const Displacement d_H{Vector3(g(rng), g(rng), g(rng)), Vector3(g(rng), g(rng), g(rng))};
    const Displacement d_E = s.to_slave(d_H);
    EXPECT_NEAR(d_E.t.norm(), 2.5 * d_H.t.norm(), 1e-12);
    X_H = geometry::apply(X_H, d_H);
    X_E = geometry::apply(X_E, d_E);
    const Displacement back = s.to_master(d_E);
    EXPECT_NEAR((back.t - d_H.t).norm(), 0, 1e-12);
  }
  // Accumulated: X_E = [R_EH R_H R_EH^T, 2.5 R_EH p_H] (the map is a homomorphism).
  EXPECT_NEAR((X_E.linear() - s.R_EH * X_H.linear() * s.R_EH.transpose()).norm(), 0, 1e-9);
  EXPECT_NEAR((X_E.translation() - 2.5 * s.R_EH * X_H.translation()).norm(), 0, 1e-9);
}

TEST(ScriptedSource, PlaysSegmentsThenStops) {
  HandleSample a, b;
  a.wrench_H.f = Vector3(1, 0, 0);
  b.wrench_H.f = Vector3(0, 2, 0);
  b.buttons = 4;
  ScriptedSource src({{2, a}, {1, b}});
  HandleSample s;
  ASSERT_TRUE(src.poll(s));
  EXPECT_EQ(s.wrench_H.f, a.wrench_H.f);
  ASSERT_TRUE(src.poll(s));
  ASSERT_TRUE(src.poll(s));
  EXPECT_EQ(s.wrench_H.f, b.wrench_H.f);
  EXPECT_EQ(s.buttons, 4u);
  EXPECT_FALSE(src.poll(s));
  EXPECT_TRUE(src.finished());
}

TEST(EventSource, ReturnsTheLatestPushedSample) {
  EventSource src;
  HandleSample s;
  EXPECT_FALSE(src.poll(s));
  HandleSample a;
  a.wrench_H.tau = Vector3(0, 0, 0.3);
  src.push(a);
  ASSERT_TRUE(src.poll(s));
  EXPECT_EQ(s.wrench_H.tau, a.wrench_H.tau);
  ASSERT_TRUE(src.poll(s));  // held until replaced
}

TEST(SpaceMouseSource, AbsentLibraryIsReportedNotThrown) {
  SpaceMouseSource::Options o;
  o.library = "libspnav-does-not-exist.so.99";
  std::string why;
  // Either the real library is installed and the daemon absent/present, or nothing: never a throw.
  auto s = SpaceMouseSource::open(o, &why);
  if (!s) {
    EXPECT_FALSE(why.empty());
  }
}

TEST(SpaceMouseSource, CountsScaleToNewtonsThroughTheAxisMap) {
  SpaceMouseSource::Options o;
  o.R_HS = geometry::rpy_to_matrix(Vector3(M_PI / 2, 0, 0));  // y up -> z up
  const int counts[6] = {350, 175, 0, 0, 0, -350};
  const Wrench w = SpaceMouseSource::to_wrench(counts, o);
  EXPECT_NEAR((w.f - o.R_HS * Vector3(10, 5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((w.tau - o.R_HS * Vector3(0, 0, -0.5)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace teleprog::master
