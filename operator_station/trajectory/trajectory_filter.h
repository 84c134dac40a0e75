#pragma once
// The trajectory filter of seed §7: approximates the sampled wrist trajectory of one contact
// state by a polygonal path of straight-line translations and rotations that stays inside the
// "space tunnel" of radii eps_t (translation) and eps_r (rotation) around the samples.
//
// A segment Seg(p_i1, p_i2) approximates the samples i1 <= i <= i2 when every p_i passes the
// closeness test of Eq. 30:  max(|t - t_i| / eps_t, |r - r_i| / eps_r) < 1, with t (r) the point
// of Seg(t_i1, t_i2) (Seg(r_i1, r_i2)) closest to t_i (r_i). Only the free DOF of the contact state
// take part (§7, last paragraph): the others are masked out.
//
// Orientation: a sample's r is the rotation vector (axis * angle, rad) of R_W0^T R_Wi, i.e. the
// orientation relative to the first sample, expressed in the first sample's frame. This makes
// the orientation coordinates a vector space around the path (RPY triples would wrap at +-pi and
// distort near pitch +-pi/2), and matches the seed's use of a Euclidean norm |r - r_i|.

#include "common/geometry/pose.h"

#include <array>
#include <cstddef>
#include <vector>

namespace teleprog::trajectory {

/// The seed's generalized position p_i = (t_i, r_i) in the filtering frame R.
struct GeneralizedPosition {
  geometry::Vector3 t = geometry::Vector3::Zero();  ///< [m]
  geometry::Vector3 r = geometry::Vector3::Zero();  ///< rotation vector [rad], see header
};

enum class Subdivision {
  kBinary,    ///< cut at j = max((i1 + i2) / 2, i) at the first sample i failing Eq. 30 (§7)
  kFarthest,  ///< cut at the sample farthest from the segment (the seed's first variant)
};

struct TunnelParams {
  double eps_t_m = 0.002;    ///< translational tunnel radius
  double eps_r_rad = 0.02;   ///< rotational tunnel radius
  /// Free DOF taking part in the test, in the order (tx, ty, tz, rx, ry, rz) of frame R.
  std::array<bool, 6> free_dof{true, true, true, true, true, true};
  Subdivision subdivision = Subdivision::kBinary;
};

/// Checks the parameters. @throws std::invalid_argument naming the field when eps_t_m or
/// eps_r_rad is not a finite number > 0.
void validate(const TunnelParams& params);

/// The closeness ratio of Eq. 30 of sample q against Seg(a, b) (masked); < 1 means inside.
double closeness(const GeneralizedPosition& a, const GeneralizedPosition& b,
                 const GeneralizedPosition& q, const TunnelParams& params);

/// Indices of the samples kept as the vertices of the approximating path: always 0 and n-1
/// (for n >= 2), strictly increasing. Every sample i between two consecutive kept indices k_a <
/// i < k_b satisfies closeness(p[k_a], p[k_b], p[i]) < 1.
/// @throws std::invalid_argument for invalid params or any non-finite sample (naming its index).
std::vector<std::size_t> filter(const std::vector<GeneralizedPosition>& samples,
                                const TunnelParams& params);

/// Samples of wrist poses X_RE_i as generalized positions in frame R (see header comment).
std::vector<GeneralizedPosition> to_generalized(const std::vector<geometry::Pose>& X_RE);

/// Rotation vector (axis * angle) of a rotation matrix, angle in [0, pi] (common/geometry).
using geometry::rotation_vector;

}  // namespace teleprog::trajectory
