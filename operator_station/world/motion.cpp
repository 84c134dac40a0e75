#include "operator_station/world/motion.h"

#include <Eigen/Geometry>

#include <cmath>

namespace teleprog::world {

using geometry::Matrix3;
using geometry::Pose;
using geometry::Vector3;

namespace {
// V(theta) = I + (1-cos)/th^2 W + (th - sin)/th^3 W^2 and its inverse.
Matrix3 left_jacobian(const Vector3& w) {
  const double th = w.norm();
  const Matrix3 W = geometry::skew(w);
  if (th < 1e-6) return Matrix3::Identity() + 0.5 * W + W * W / 6.0;
  return Matrix3::Identity() + (1 - std::cos(th)) / (th * th) * W +
         (th - std::sin(th)) / (th * th * th) * W * W;
}
}  // namespace

Twist log_se3(const Pose& X) {
  Twist xi;
  const Eigen::AngleAxisd aa(X.linear());
  xi.omega = aa.axis() * aa.angle();
  if (aa.angle() == 0.0) xi.omega.setZero();
  xi.v = left_jacobian(xi.omega).inverse() * X.translation();
  return xi;
}

Pose exp_se3(const Twist& xi, double s) {
  const Vector3 w = xi.omega * s;
  const double th = w.norm();
  Pose X = Pose::Identity();
  if (th > 0) X.linear() = Eigen::AngleAxisd(th, w / th).toRotationMatrix();
  X.translation() = left_jacobian(w) * (xi.v * s);
  return X;
}

double motion_bound(const Twist& xi, const Vector3& c, double r) {
  return (xi.v + xi.omega.cross(c)).norm() + xi.omega.norm() * r;
}

}  // namespace teleprog::world
