#pragma once
// Time of contact of one pair along one step's screw motions (seed Eq. 8-9, evaluated on the exact
// motion, not linearised): the first parameter s at which the gap between the pair's two nearest
// points, measured along their fixed normal as both points ride on their frames, reaches the
// pair's threshold. Internal to tp_world; the step takes the smallest over its near pairs.
//
//   const ScrewPath E{&X_WE0, &X_WE1, &xi_E};           // the frame MO rides on
//   const TimeOfContact t = time_of_contact(E, nullptr, {p_A_W, p_B_W, d}, 0.0, eps, 0.0, 1.0, tol);
//   if (t.valid) ... t.s ...                              // 1.0: no contact within [0, 1]

#include "operator_station/world/motion.h"

#include <cmath>

namespace teleprog::world::detail {

/// One frame's motion over a step: X_WF(s) = X_WF0 exp(s xi) (motion.h), with X_WF(0) = X_WF0
/// and X_WF(1) = X_WF1 exactly (the pose the frame gets when the step completes). Points to the
/// step's scratch: no copies.
struct ScrewPath {
  const geometry::Pose* X_WF0 = nullptr;
  const geometry::Pose* X_WF1 = nullptr;
  const Twist* xi = nullptr;
  geometry::Pose at(double s) const {
    return s == 0 ? *X_WF0 : s == 1 ? *X_WF1 : geometry::Pose(*X_WF0 * exp_se3(*xi, s));
  }
  bool translates_only() const { return xi->omega.isZero(0.0); }
};

/// A pair's nearest points (in W) and their distance, where the pair was last evaluated.
struct NearestPoints {
  geometry::Vector3 p_A_W, p_B_W;
  double distance_m;
};

struct TocTolerances {
  double penetration_m;  ///< WorldParams::penetration_tolerance_m
  double contact_m;      ///< WorldParams::contact_tolerance_m
};

struct TimeOfContact {
  double s;    ///< first s in [a, b] at which the gap reaches the threshold; b when none; a when blocked
  bool valid;  ///< false: the points give no model (no distance, or already beyond the threshold at a)
};

/// Time of contact of the pair whose nearest points `at_ref` were evaluated at s_ref (a or b):
/// point A rides on path A, point B on path B (nullptr: B is fixed in W). The gap
/// h(s) = n . (p_B(s) - p_A(s)) - threshold_m with n the unit normal from A to B at s_ref.
/// At a already at contact and closing in (Eq. 8: negative slope) the answer is a; for pure
/// translations the Eq. 9 fraction t = -(d - eps) / delta_d is exact; otherwise h is sampled and
/// its first crossing bracketed (first_crossing).
TimeOfContact time_of_contact(const ScrewPath& A, const ScrewPath* B, const NearestPoints& at_ref,
                              double s_ref, double threshold_m, double a, double b,
                              const TocTolerances& tol);

/// The first crossing of h below -delta on [a, b], given ha = h(a) >= -delta: kSamples evenly
/// spaced samples find the first one below -delta, then Illinois regula falsi between it and the
/// sample before, converged to 1e-15 (on the side where h >= 0). Returns b when no sample is
/// below -delta, the last sample above when it is already below 0.
template <class H>
double first_crossing(H&& h, double a, double b, double ha, double delta) {
  constexpr int kSamples = 8;
  double lo = a, hlo = ha, hi = b, hhi = 0;
  bool found = false;
  for (int j = 1; j <= kSamples; ++j) {
    const double s = a + (b - a) * j / kSamples;
    const double hs = h(s);
    if (hs < -delta) {
      hi = s, hhi = hs, found = true;
      break;
    }
    lo = s, hlo = hs;
  }
  if (!found) return b;
  if (hlo < 0) return lo;
  int side = 0;
  for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {  // Illinois regula falsi
    double s = (lo * hhi - hi * hlo) / (hhi - hlo);
    if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
    const double hs = h(s);
    if (hs >= 0) {
      lo = s, hlo = hs;
      if (side == 1) hhi *= 0.5;
      side = 1;
      if (hs <= 1e-15) break;
    } else {
      hi = s, hhi = hs;
      if (side == -1) hlo *= 0.5;
      side = -1;
    }
  }
  return lo;
}

}  // namespace teleprog::world::detail
