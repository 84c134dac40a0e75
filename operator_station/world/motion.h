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

/// A bound on the same paths without the log, from the end points of the motion X_F0F1 (the
/// frame's pose at the end of the step in its pose at the start, = exp(xi)): a point's screw
/// path is at most k times its chord |X p - p|, with k = (angle/2) / sin(angle/2), so the points
/// within r of c travel at most k (|X c - c| + angle r). Looser than the twist's bound by the
/// factor k (1 + angle^2 / 20 at most) and by the angle's series bound.
/// `angle_rad` and `k` are upper bounds (series bounds below pi/2, pi and pi/2 above).
struct ChordBound {
  geometry::Pose X_F0F1 = geometry::Pose::Identity();
  double angle_rad = 0;  ///< >= the rotation angle of X_F0F1
  double k = 1;          ///< >= screw path / chord for every point
};
/// Precondition: X_F0F1's rotation is orthonormal (to rounding).
ChordBound chord_bound(const geometry::Pose& X_F0F1);
/// Upper bound [m] on the path of any point within `radius_m` of `center_F` along the screw
/// motion exp(s log X), s in [0, 1].
double motion_bound(const ChordBound& b, const geometry::Vector3& center_F, double radius_m);

}  // namespace teleprog::world
