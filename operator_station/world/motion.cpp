#include "operator_station/world/motion.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace teleprog::world {

using geometry::Matrix3;
using geometry::Pose;
using geometry::Vector3;

namespace {
// The coefficients of V(theta) = I + A W + B W^2 (A = (1 - cos)/th^2, B = (th - sin)/th^3) and of
// V^-1 = I - W/2 + C W^2 (C = (1 - th sin / (2 (1 - cos)))/th^2). Their closed forms cancel
// badly for small angles (1 - cos(1e-5) keeps 6 digits), and per-step rotations of the haptic
// loop are that small: Taylor series below 0.1 rad (error < 1e-15 relative there).
constexpr double kSeriesAngle = 0.1;

void v_coefficients(double th, double* A, double* B) {
  const double t2 = th * th;
  if (th < kSeriesAngle) {
    *A = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0)));
    *B = 1.0 / 6.0 - t2 / 120.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0)));
    return;
  }
  *A = (1.0 - std::cos(th)) / t2;
  *B = (th - std::sin(th)) / (t2 * th);
}

double v_inverse_coefficient(double th) {
  const double t2 = th * th;
  if (th < kSeriesAngle) return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0;
  return (1.0 - th * std::sin(th) / (2.0 * (1.0 - std::cos(th)))) / t2;
}

// The vector of R's skew part (R - R^T)/2, doubled: 2 sin(angle) axis.
Vector3 twice_sin_axis(const Matrix3& R) { return Vector3(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1)); }

// The rotation vector of a rotation from its skew part (2 sin(angle) axis) and trace
// (1 + 2 cos(angle)) with one atan2: the world step takes it for the frames it interpolates,
// and Eigen's AngleAxis (geometry::rotation_vector) goes through a quaternion (a sqrt, a
// division, a norm and the atan2), twice the cost. Near pi the skew part vanishes with the axis
// in it: the quaternion path there (cos < -0.9, angle > 2.69 rad). A rotation that drifted from
// orthonormal by e gives an angle off by ~e either way.
Vector3 rotation_vector_of_rotation(const Matrix3& R) {
  const Vector3 w = twice_sin_axis(R);
  const double c = 0.5 * (R.trace() - 1.0);
  if (c < -0.9) return geometry::rotation_vector(R);
  const double two_sin = w.norm();
  return two_sin == 0.0 ? Vector3::Zero() : Vector3(w * (std::atan2(0.5 * two_sin, c) / two_sin));
}
}  // namespace

Twist log_se3(const Pose& X) {
  Twist xi;
  xi.omega = rotation_vector_of_rotation(X.linear());
  // v = V^-1 t, applied directly (no matrix built).
  const Vector3& t = X.translation();
  const Vector3 wt = xi.omega.cross(t);
  xi.v = t - 0.5 * wt + v_inverse_coefficient(xi.omega.norm()) * xi.omega.cross(wt);
  return xi;
}

Pose exp_se3(const Twist& xi, double s) {
  const Vector3 w = xi.omega * s;
  const double th = w.norm();
  double A = 0, B = 0;
  v_coefficients(th, &A, &B);
  // Rodrigues, R = I + (sin th / th) W + A W^2 with W = [w]x, from the same series as V below
  // 0.1 rad (no sincos: the world step interpolates every frame with this), closed form above.
  const double t2 = th * th;
  const double sinc = th < kSeriesAngle ? 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)))
                                        : std::sin(th) / th;
  // W^2 = w w^T - th^2 I: R = (1 - A th^2) I + sinc W + A w w^T.
  Matrix3 R = A * (w * w.transpose()) + geometry::skew(sinc * w);
  R.diagonal().array() += 1.0 - A * t2;
  Pose X = Pose::Identity();
  X.linear() = R;
  const Vector3 u = xi.v * s;
  const Vector3 wu = w.cross(u);
  X.translation() = u + A * wu + B * w.cross(wu);
  return X;
}

double motion_bound(const Twist& xi, const Vector3& c, double r) {
  return (xi.v + xi.omega.cross(c)).norm() + xi.omega.norm() * r;
}

ChordBound chord_bound(const Pose& X) {
  constexpr double kPi = 3.14159265358979323846;
  ChordBound b;
  b.X_F0F1 = X;
  const Matrix3& R = X.linear();
  const double cos_angle = 0.5 * (R.trace() - 1.0);
  if (!(cos_angle > 0.0)) {  // beyond pi/2 (never within a haptic step): the bounds for any angle
    b.angle_rad = kPi;
    b.k = 0.5 * kPi;
    return b;
  }
  // sin(angle) from the skew part, exact for small angles where 1 - cos(angle) is not. asin's
  // series has coefficients 1, then at most 1/6: asin(s) <= s + s^3 / (6 (1 - s^2)).
  const double s = std::min(1.0, 0.5 * twice_sin_axis(R).norm());
  const double angle = s < 0.99 ? s + s * s * s / (6.0 * (1.0 - s * s)) : 0.5 * kPi;
  // Slack for the rounding of s (a few ulps of R's entries).
  b.angle_rad = std::min(0.5 * kPi, angle) * (1.0 + 1e-12) + 1e-15;
  // x / sin(x) - 1 <= x^2 / 5 for x = angle/2 <= pi/4 (its series coefficients are positive, and
  // (x / sin(x) - 1) / x^2 rises from 1/6 to 0.18 there).
  b.k = 1.0 + b.angle_rad * b.angle_rad / 20.0;
  return b;
}

double motion_bound(const ChordBound& b, const Vector3& c, double r) {
  // A point p within r of c: |X p - p| <= |X c - c| + |R - I| r, and |R - I| = 2 sin(angle/2) <= angle.
  return b.k * ((b.X_F0F1 * c - c).norm() + b.angle_rad * r);
}

}  // namespace teleprog::world
