#pragma once
// Our own GJK distance between two convex polytopes (seed §5.3, Gilbert-Johnson-Keerthi), used to
// certify and, when needed, refine FCL's answer. Supports are found by hill climbing along edges,
// warm-started from the previous step's support vertices (the seed's "initial estimation of
// S(C_0)"). Every result carries a certified lower bound on the distance from the support
// functions, so the caller knows how exact it is.

#include "operator_station/world/polyhedron.h"

namespace teleprog::world {

/// Warm-start state kept per monitored pair between steps.
struct GjkWarmStart {
  Vector3 direction_W = Vector3::UnitX();  ///< last separating direction (B - A)
  int support_A = 0;                       ///< last support vertex indices (hill-climb starts)
  int support_B = 0;
  bool valid = false;
};

struct GjkResult {
  double distance_m = 0.0;     ///< |p_B - p_A| (an upper bound on the true distance)
  double lower_bound_m = 0.0;  ///< certified: true distance >= lower_bound_m
  bool overlapping = false;    ///< the polytopes intersect (distance 0)
  Vector3 p_A_W = Vector3::Zero();
  Vector3 p_B_W = Vector3::Zero();
  int iterations = 0;
};

/// Distance between convex polytopes A (pose X_WA) and B (pose X_WB). Preconditions: both are
/// convex (Polyhedron::is_convex()). `warm` may be null; when given it seeds and is updated.
/// Converges until the certified gap distance - lower_bound <= max(abs_tol_m, rel_tol*distance).
GjkResult gjk_distance(const Polyhedron& A, const Pose& X_WA, const Polyhedron& B, const Pose& X_WB,
                       GjkWarmStart* warm = nullptr, double abs_tol_m = 1e-13,
                       double rel_tol = 1e-12);

/// Certified lower bound on dist(A, B) along unit direction n_W (pointing from A towards B):
/// min_b b.n - max_a a.n. Hill-climbs from the warm indices and updates them.
double support_lower_bound(const Polyhedron& A, const Pose& X_WA, const Polyhedron& B,
                           const Pose& X_WB, const Vector3& n_W, int* support_A, int* support_B);

}  // namespace teleprog::world
