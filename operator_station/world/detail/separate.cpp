// World::separate: moves E out of the penetrating pairs one at a time (see world.h).
#include "operator_station/world/detail/evaluation.h"

#include <algorithm>
#include <limits>

namespace teleprog::world::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The deepest pair in penetration at the last evaluation whose second body is in the
// environment (-1: none). Only E moves here: pairs of two moving bodies are not separated
// (they then stay in penetration and separate() reports failure).
int deepest_pair(const WorldModel& m, const WorldData& d) {
  int worst = -1;
  double worst_gap = kInf;
  for (std::size_t i = 0; i < d.pairs.size(); ++i) {
    const PairState& st = d.state_now[i];
    if (!st.exact || d.placement[static_cast<std::size_t>(d.pairs[i].env_body)].frame != kEnvironment) continue;
    const double gap = st.overlapping ? -kInf : st.d - d.scratch.thresholds[i];
    if (gap < -m.params().penetration_tolerance_m && gap < worst_gap) worst_gap = gap, worst = static_cast<int>(i);
  }
  return worst;
}

// The shortest translation of pair i's moving piece out of the other to its envelope, along a
// face normal of either piece (the separating-axis test on face normals, exact for touching
// boxes): its length in *t_m (+inf when none), its direction returned.
Vector3 way_out(const WorldModel& m, const WorldData& d, std::size_t i, double* t_m) {
  const MonitoredPair& u = d.pairs[i];
  const Polyhedron& A = m.engine().shape(u.moving_shape);
  const Polyhedron& B = m.engine().shape(u.env_shape);
  const Pose X_WA = piece_pose(d, u.moving_body, d.scratch.X0), X_WB = piece_pose(d, u.env_body, d.scratch.X0);
  const double eps = envelope_m(m.params(), u);
  auto lowest = [](const Polyhedron& P, const Pose& X, const Vector3& n) {
    double lo = kInf;
    for (const Vector3& v : P.vertices()) lo = std::min(lo, n.dot(X * v));
    return lo;
  };
  double best_t = kInf;
  Vector3 best_u = Vector3::Zero();
  auto consider = [&](const Vector3& n) {  // move A along n until it clears B by eps
    const double t = -lowest(B, X_WB, -n) + eps - lowest(A, X_WA, n);
    if (t < best_t) best_t = t, best_u = n;
  };
  for (const auto& f : B.faces()) consider(X_WB.linear() * f.normal_O);
  for (const auto& f : A.faces()) consider(-(X_WA.linear() * f.normal_O));
  *t_m = best_t;
  return best_u;
}

void place_E(const WorldModel& m, WorldData& d, const Pose& X_WE) {
  d.X_WF[kEndEffector] = X_WE;
  d.state_now_valid = false;
  evaluate(m, d);
}

}  // namespace

double separate(const WorldModel& m, WorldData& d, double max_m) {
  if (!evaluate(m, d).penetration) return 0.0;
  const Pose X_WE0 = d.X_WF[kEndEffector];
  const double tol_pen = m.params().penetration_tolerance_m;
  Vector3 moved = Vector3::Zero();
  // One penetrating pair at a time, out along the face normal of either piece that needs the
  // shortest translation, to epsilon plus the penetration tolerance: the pair is then in
  // contact, not apart.
  for (int iter = 0; iter < 16 && d.result.penetration; ++iter) {
    const int worst = deepest_pair(m, d);
    if (worst < 0) break;
    double t = 0;
    const Vector3 direction = way_out(m, d, static_cast<std::size_t>(worst), &t);
    if (!(t > 0) || t == kInf) break;
    moved += (t + tol_pen) * direction;
    if (moved.norm() > max_m) break;
    Pose X = X_WE0;
    X.translation() += moved;
    place_E(m, d, X);
  }
  if (!d.result.penetration && moved.norm() <= max_m) return moved.norm();
  place_E(m, d, X_WE0);
  return -1.0;
}

}  // namespace teleprog::world::detail
