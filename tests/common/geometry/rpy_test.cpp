#include "common/geometry/rpy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace teleprog::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Round-trips are exact up to a few ulps of the trigonometric functions.
constexpr double kTol = 1e-12;

TEST(Rpy, PureYawAboutZIsRollInPaulsNaming) {
  // Paul: roll phi is about z. r = (0, 0, pi/2) turns x onto y.
  const Matrix3 R = rpy_to_matrix(Vector3(0, 0, kPi / 2));
  EXPECT_TRUE(R.col(0).isApprox(Vector3(0, 1, 0), kTol));
  EXPECT_TRUE(R.col(2).isApprox(Vector3(0, 0, 1), kTol));
}

TEST(Rpy, ComposesAsRotZTimesRotYTimesRotX) {
  const Vector3 r(0.3, -0.4, 1.1);
  const Matrix3 expected = (Eigen::AngleAxisd(1.1, Vector3::UnitZ()) *
                            Eigen::AngleAxisd(-0.4, Vector3::UnitY()) *
                            Eigen::AngleAxisd(0.3, Vector3::UnitX()))
                               .toRotationMatrix();
  EXPECT_TRUE(rpy_to_matrix(r).isApprox(expected, kTol));
}

TEST(Rpy, PaulsWorkedCaseRecoversTheAngles) {
  // Angles inside Paul's principal branch come back unchanged.
  const Vector3 r(0.2, 0.5, -2.0);
  EXPECT_TRUE(matrix_to_rpy(rpy_to_matrix(r)).isApprox(r, kTol));
}

TEST(Rpy, RoundTripOverSeededRandomRotationsReproducesTheMatrix) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < 2000; ++i) {
    const Matrix3 R = rpy_to_matrix(Vector3(angle(rng), angle(rng) / 2, angle(rng)));
    EXPECT_TRUE(rpy_to_matrix(matrix_to_rpy(R)).isApprox(R, 1e-10)) << "sample " << i;
  }
}

TEST(Rpy, RoundTripHoldsAtAndNearPitchPlusMinusHalfPi) {
  for (double sign : {1.0, -1.0}) {
    for (double offset : {0.0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3}) {
      for (double roll : {-2.5, 0.0, 0.7}) {
        for (double yaw : {-1.0, 0.0, 3.0}) {
          const double pitch = sign * (kPi / 2 - offset);
          const Matrix3 R = rpy_to_matrix(Vector3(yaw, pitch, roll));
          const Vector3 r = matrix_to_rpy(R);
          EXPECT_TRUE(rpy_to_matrix(r).isApprox(R, 1e-9))
              << "pitch offset " << offset << " roll " << roll << " yaw " << yaw;
          EXPECT_NEAR(r.y(), pitch, 1e-6);
        }
      }
    }
  }
}

TEST(Rpy, PitchIsInPaulsPrincipalRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < 500; ++i) {
    const Vector3 r = matrix_to_rpy(rpy_to_matrix(Vector3(angle(rng), angle(rng), angle(rng))));
    EXPECT_LE(std::abs(r.y()), kPi / 2 + kTol);
  }
}

}  // namespace
}  // namespace teleprog::geometry
