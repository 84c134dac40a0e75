#include "common/geometry/displacement.h"

#include "common/geometry/rpy.h"

#include <gtest/gtest.h>

#include <random>

namespace teleprog::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-12;

TEST(FrameFromYZ, OrthogonalUnitAxesGiveSeedEq4Columns) {
  const Matrix3 R_AB = frame_from_y_z(Vector3(0, 0, 1), Vector3(1, 0, 0));
  EXPECT_TRUE(R_AB.col(0).isApprox(Vector3(0, 1, 0), kTol));  // y x z = z_A x x_A = y_A
  EXPECT_TRUE(R_AB.col(1).isApprox(Vector3(0, 0, 1), kTol));
  EXPECT_TRUE(R_AB.col(2).isApprox(Vector3(1, 0, 0), kTol));
  EXPECT_NEAR(R_AB.determinant(), 1.0, kTol);
}

TEST(FrameFromYZ, NearlyOrthogonalInputsAreOrthonormalised) {
  const Matrix3 R = frame_from_y_z(Vector3(0, 2, 0), Vector3(0.01, 0.05, 3));
  EXPECT_TRUE((R.transpose() * R).isApprox(Matrix3::Identity(), kTol));
  EXPECT_TRUE(R.col(1).isApprox(Vector3(0, 1, 0), kTol));
}

TEST(FrameFromYZ, ParallelAxesAreRejectedWithAReason) {
  try {
    frame_from_y_z(Vector3(0, 1, 0), Vector3(0, 2, 0));
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parallel"), std::string::npos);
  }
  EXPECT_THROW(frame_from_y_z(Vector3::Zero(), Vector3(0, 0, 1)), std::invalid_argument);
}

TEST(MapRotation, RotationAboutAxOfARotatedFrameIsAboutMinusYOfB) {
  // B is A turned by +90 deg about z, so A's x axis is B's -y axis (seed App. A.3).
  const Matrix3 R_AB = rpy_to_matrix(Vector3(0, 0, kPi / 2));
  const double theta = 0.3;
  EXPECT_TRUE(map_rotation_vector(R_AB.transpose(), Vector3(theta, 0, 0))
                  .isApprox(Vector3(0, -theta, 0), kTol));
  EXPECT_TRUE(map_rpy(R_AB, Vector3(theta, 0, 0)).isApprox(Vector3(0, -theta, 0), kTol));
}

TEST(MapRotation, RpyMappingAgreesWithConjugationForRandomFrames) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Matrix3 R_AB = rpy_to_matrix(Vector3(angle(rng), angle(rng), angle(rng)));
    const Vector3 r_A(0.2 * angle(rng), 0.2 * angle(rng), 0.2 * angle(rng));
    const Matrix3 R_B = rpy_to_matrix(map_rpy(R_AB, r_A));
    EXPECT_TRUE(R_B.isApprox(R_AB.transpose() * rpy_to_matrix(r_A) * R_AB, 1e-10));
  }
}

TEST(DisplacePoint, QuarterTurnAboutZMovesUnitXPointToUnitY) {
  // Seed App. A.4 Eq. 11: dp = t + R p - p.
  const Displacement d{Vector3(0.1, 0, 0), Vector3(0, 0, kPi / 2)};
  const Displacement dp = displace_point(d, Vector3(1, 0, 0));
  EXPECT_TRUE(dp.t.isApprox(Vector3(0.1 - 1.0, 1.0, 0), kTol));
  EXPECT_TRUE(dp.r.isApprox(d.r, kTol));
}

TEST(DisplacePoint, AgreesWithApplyingTheFrameMotion) {
  const Pose X_WF = make_pose_rpy(Vector3(1, 2, 3), Vector3(0.1, 0.2, 0.3));
  const Displacement d{Vector3(0.01, -0.02, 0.03), Vector3(0.05, -0.04, 0.02)};
  const Vector3 p_FoP_F(0.3, 0.1, -0.2);
  const Vector3 before_W = X_WF * p_FoP_F;
  const Vector3 after_W = apply(X_WF, d) * p_FoP_F;
  const Displacement dp = displace_point(d, p_FoP_F);
  EXPECT_TRUE((X_WF.linear() * dp.t).isApprox(after_W - before_W, 1e-12));
}

TEST(Displacement, PoseConversionRoundTrips) {
  const Displacement d{Vector3(0.1, 0.2, -0.3), Vector3(0.4, -0.5, 0.6)};
  const Displacement back = from_pose(to_pose(d));
  EXPECT_TRUE(back.t.isApprox(d.t, kTol));
  EXPECT_TRUE(back.r.isApprox(d.r, kTol));
  EXPECT_TRUE(Displacement::from_vector(d.as_vector()).t.isApprox(d.t));
}

TEST(Pose, OrthonormalizeProjectsANoisyRotationBackOntoSO3) {
  Matrix3 R = rpy_to_matrix(Vector3(0.3, 0.2, 0.1));
  R(0, 1) += 1e-3;
  const Matrix3 Q = orthonormalize(R);
  EXPECT_TRUE((Q.transpose() * Q).isApprox(Matrix3::Identity(), kTol));
  EXPECT_NEAR(Q.determinant(), 1.0, kTol);
  EXPECT_LT((Q - R).norm(), 2e-3);
}

TEST(Pose, DistancesBetweenPoses) {
  const Pose a = make_pose_rpy(Vector3(0, 0, 0), Vector3(0, 0, 0));
  const Pose b = make_pose_rpy(Vector3(3, 4, 0), Vector3(0, 0, 0.5));
  EXPECT_NEAR(translation_distance(a, b), 5.0, kTol);
  EXPECT_NEAR(rotation_angle(a, b), 0.5, 1e-12);
  EXPECT_TRUE(is_finite(b));
}

}  // namespace
}  // namespace teleprog::geometry

namespace teleprog::geometry {
namespace {

TEST(RotationVector, IsAxisTimesAngleAndZeroForTheIdentity) {
  EXPECT_TRUE(rotation_vector(Matrix3::Identity()).isZero(0.0));
  const Vector3 w(0.1, -0.2, 0.3);
  const Matrix3 R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  EXPECT_TRUE(rotation_vector(R).isApprox(w, 1e-12));
}

// The tiny angles of a haptic step, both sides of the quaternion conversion's switch at trace 0
// (2 pi / 3 = 2.094 rad: from the trace below, from the largest diagonal entry above), and
// within 1e-9 of pi.
TEST(RotationVector, RecoversAxisTimesAngleFromTinyAnglesToNearlyPi) {
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  for (const double angle : {1e-12, 1e-6, 1e-3, 0.5, 2.09, 2.10, 2.7, 3.0, 3.14159265258979}) {
    for (int k = 0; k < 20; ++k) {
      const Vector3 axis = Vector3(g(rng), g(rng), g(rng)).normalized();
      const Matrix3 R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      // 1e-12 rad: a few ulps of R's entries (each branch divides by a component >= 1/2).
      EXPECT_LT((rotation_vector(R) - angle * axis).norm(), 1e-12) << angle;
    }
  }
}

}  // namespace
}  // namespace teleprog::geometry
