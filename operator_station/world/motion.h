#pragma once
// Screw interpolation of one step's motion: X(s) = X0 * exp(s * xi), xi = log(X0^-1 X1), a body
// twist (omega, v) in the moving frame. A pivot about a fixed point stays a pivot for every s.

#include "common/geometry/pose.h"

namespace teleprog::world {

struct Twist {
  geometry::Vector3 omega = geometry::Vector3::Zero();  ///< rad per unit s, in the moving frame
  geometry::Vector3 v = geometry::Vector3::Zero();      ///< m per unit s, in the moving frame
};

/// log of a rigid transform (rotation angle below pi).
Twist log_se3(const geometry::Pose& X);
/// exp(s * xi).
geometry::Pose exp_se3(const Twist& xi, double s);
/// Upper bound on how far any point within `radius_m` of `center_F` (moving frame coordinates)
/// travels for s in [0, 1]: |v + omega x c| + |omega| r (the body speed is constant in s).
double motion_bound(const Twist& xi, const geometry::Vector3& center_F, double radius_m);

}  // namespace teleprog::world
