// Screw interpolation of a world step (operator_station/world/motion.h): log and exp invert each
// other, and motion_bound bounds how far points of a piece travel along the screw.
#include "operator_station/world/motion.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <random>

namespace teleprog::world {
namespace {

using geometry::Pose;
using geometry::Vector3;

Vector3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vector3(u(rng), u(rng), u(rng));
}

// A twist turning by `angle` about a random axis, with a random v of components up to v_max.
Twist random_twist(std::mt19937& rng, double angle, double v_max) {
  Twist xi;
  xi.omega = angle * random_vector(rng, 1.0).normalized();
  xi.v = random_vector(rng, v_max);
  return xi;
}

// Angles from 1e-9 rad (the series branches of V, V^-1 and the rotation) through 0.1 (where they
// switch to closed forms) to 3 rad.
TEST(ScrewMotion, LogThenExpGivesBackThePoseAtEverySize) {
  std::mt19937 rng(5);
  for (const double angle : {0.0, 1e-9, 1e-6, 9.9e-4, 1.01e-3, 0.0999, 0.1, 0.1001, 1.0, 2.5, 3.1}) {
    for (int k = 0; k < 50; ++k) {
      const Twist xi = random_twist(rng, angle, 0.5);
      const Pose X = exp_se3(xi, 1.0);
      const Twist back = log_se3(X);
      // 1e-12: a few ulps of the 0.5 m translations and the rotation's round-off.
      EXPECT_LT((back.omega - xi.omega).norm(), 1e-12) << angle;
      EXPECT_LT((back.v - xi.v).norm(), 1e-12) << angle;
      const Pose again = exp_se3(back, 1.0);
      EXPECT_LT((again.matrix() - X.matrix()).lpNorm<Eigen::Infinity>(), 1e-12) << angle;
    }
  }
}

TEST(ScrewMotion, ExpTurnsByEigensAngleAxisRotationOnBothSidesOfTheSeriesSwitch) {
  std::mt19937 rng(11);
  for (const double angle : {1e-9, 1e-4, 0.0999, 0.1, 0.1001, 1.0, 3.1}) {
    for (int k = 0; k < 20; ++k) {
      const Twist xi = random_twist(rng, angle, 0.5);
      for (const double s : {0.3, 1.0}) {
        const Eigen::Matrix3d R = exp_se3(xi, s).linear();
        const Eigen::Matrix3d expected = Eigen::AngleAxisd(s * angle, xi.omega.normalized()).toRotationMatrix();
        // 1e-15: a few ulps of unit entries (the series is exact to 1e-17 below 0.1 rad).
        EXPECT_LT((R - expected).lpNorm<Eigen::Infinity>(), 1e-15) << angle << " s " << s;
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).lpNorm<Eigen::Infinity>(), 1e-15) << angle;
      }
    }
  }
}

TEST(ScrewMotion, NoPointOfAPieceTravelsFartherThanTheMotionBound) {
  std::mt19937 rng(9);
  for (int k = 0; k < 200; ++k) {
    Twist xi;
    xi.omega = random_vector(rng, 0.5);
    xi.v = random_vector(rng, 0.1);
    const Vector3 c = random_vector(rng, 0.3);
    const double r = 0.05;
    const double bound = motion_bound(xi, c, r);
    for (int j = 0; j < 20; ++j) {
      const Vector3 p = c + r * random_vector(rng, 1.0).normalized() * std::uniform_real_distribution<double>(0, 1)(rng);
      for (const double s : {0.25, 0.5, 1.0}) {
        EXPECT_LE((exp_se3(xi, s) * p - p).norm(), s * bound + 1e-12);
      }
    }
  }
}

// The log-free bound: never below any point's screw path |v + omega x p| (constant speed in s),
// for rotations from 1e-9 rad to nearly pi; and, for a haptic step's small rotations, no looser
// than the twist's bound by more than k - 1 (at most angle^2 / 20 here, with the angle's upper
// bound; the test allows twice that).
TEST(ScrewMotion, TheChordBoundCoversEveryPointsScrewPathAndIsTightForSmallRotations) {
  std::mt19937 rng(13);
  for (const double angle : {0.0, 1e-9, 1e-4, 1e-2, 0.3, 1.0, 1.5, 1.6, 2.5, 3.1}) {
    for (int k = 0; k < 50; ++k) {
      const Twist xi = random_twist(rng, angle, 0.1);
      const Pose X = exp_se3(xi, 1.0);
      const ChordBound b = chord_bound(X);
      const Vector3 c = random_vector(rng, 0.3);
      const double r = 0.05;
      const double bound = motion_bound(b, c, r);
      for (int j = 0; j < 20; ++j) {
        const Vector3 p = c + r * random_vector(rng, 1.0).normalized() * std::uniform_real_distribution<double>(0, 1)(rng);
        // 1e-15 m: the rounding of the path itself.
        EXPECT_LE((xi.v + xi.omega.cross(p)).norm(), bound + 1e-15) << angle;
      }
      if (angle <= 1e-2) {
        EXPECT_LE(bound, motion_bound(xi, c, r) * (1.0 + angle * angle / 10.0) + 1e-15) << angle;
      }
    }
  }
}

}  // namespace
}  // namespace teleprog::world
