#include "operator_station/world/gjk.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleprog::world {
namespace {

struct SV {
  Vector3 w, a, b;  // w = a - b (Minkowski difference A - B), world
  int ia, ib;
};

struct Simplex {
  SV s[4];
  double lambda[4];
  int n = 0;
};

// Closest point to the origin of the simplex; reduces it to the supporting sub-simplex.
// Returns false when the origin is inside a full tetrahedron (overlap).
bool solve(Simplex& S, Vector3& v) {
  if (S.n == 1) {
    S.lambda[0] = 1;
    v = S.s[0].w;
    return true;
  }
  if (S.n == 2) {
    const Vector3 a = S.s[0].w, b = S.s[1].w, ab = b - a;
    const double denom = ab.squaredNorm();
    const double t = denom > 0 ? -a.dot(ab) / denom : 0.0;
    if (t <= 0) {
      S.n = 1;
      S.lambda[0] = 1;
      v = a;
    } else if (t >= 1) {
      S.s[0] = S.s[1];
      S.n = 1;
      S.lambda[0] = 1;
      v = b;
    } else {
      S.lambda[0] = 1 - t;
      S.lambda[1] = t;
      v = a + ab * t;
    }
    return true;
  }
  if (S.n == 3) {
    // Ericson, Real-Time Collision Detection 5.1.5, with p = origin.
    const SV A = S.s[0], B = S.s[1], C = S.s[2];
    const Vector3 a = A.w, b = B.w, c = C.w, ab = b - a, ac = c - a;
    const double d1 = ab.dot(-a), d2 = ac.dot(-a);
    if (d1 <= 0 && d2 <= 0) {
      S.n = 1, S.s[0] = A, S.lambda[0] = 1, v = a;
      return true;
    }
    const double d3 = ab.dot(-b), d4 = ac.dot(-b);
    if (d3 >= 0 && d4 <= d3) {
      S.n = 1, S.s[0] = B, S.lambda[0] = 1, v = b;
      return true;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
      const double t = d1 / (d1 - d3);
      S.n = 2, S.s[0] = A, S.s[1] = B, S.lambda[0] = 1 - t, S.lambda[1] = t, v = a + ab * t;
      return true;
    }
    const double d5 = ab.dot(-c), d6 = ac.dot(-c);
    if (d6 >= 0 && d5 <= d6) {
      S.n = 1, S.s[0] = C, S.lambda[0] = 1, v = c;
      return true;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
      const double t = d2 / (d2 - d6);
      S.n = 2, S.s[0] = A, S.s[1] = C, S.lambda[0] = 1 - t, S.lambda[1] = t, v = a + ac * t;
      return true;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
      const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      S.n = 2, S.s[0] = B, S.s[1] = C, S.lambda[0] = 1 - t, S.lambda[1] = t, v = b + (c - b) * t;
      return true;
    }
    const double denom = 1.0 / (va + vb + vc);
    const double tv = vb * denom, tw = vc * denom;
    S.lambda[0] = 1 - tv - tw, S.lambda[1] = tv, S.lambda[2] = tw;
    v = a + ab * tv + ac * tw;
    return true;
  }
  // Tetrahedron: the origin is either inside or closest to one of the faces.
  const int faces[4][4] = {{0, 1, 2, 3}, {0, 3, 1, 2}, {0, 2, 3, 1}, {1, 3, 2, 0}};
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  Simplex best_simplex;
  Vector3 best_v = Vector3::Zero();
  for (const auto& f : faces) {
    const Vector3 a = S.s[f[0]].w, b = S.s[f[1]].w, c = S.s[f[2]].w, d = S.s[f[3]].w;
    const Vector3 nrm = (b - a).cross(c - a);
    const double sp = nrm.dot(-a), sd = nrm.dot(d - a);
    const bool degenerate = std::abs(sd) <= 1e-14 * nrm.norm() * (d - a).norm();
    if (!degenerate && sp * sd >= 0) continue;  // origin on the inner side of this face
    inside = false;
    Simplex T;
    T.n = 3;
    T.s[0] = S.s[f[0]], T.s[1] = S.s[f[1]], T.s[2] = S.s[f[2]];
    Vector3 tv;
    solve(T, tv);
    if (tv.squaredNorm() < best) best = tv.squaredNorm(), best_simplex = T, best_v = tv;
  }
  if (inside) return false;
  S = best_simplex;
  v = best_v;
  return true;
}

}  // namespace

double support_lower_bound(const Polyhedron& A, const Pose& X_WA, const Polyhedron& B,
                           const Pose& X_WB, const Vector3& n_W, int* support_A, int* support_B) {
  const int ia = A.support_climb(X_WA.linear().transpose() * n_W, support_A ? *support_A : 0);
  const int ib = B.support_climb(-(X_WB.linear().transpose() * n_W), support_B ? *support_B : 0);
  if (support_A) *support_A = ia;
  if (support_B) *support_B = ib;
  return (X_WB * B.vertices()[ib]).dot(n_W) - (X_WA * A.vertices()[ia]).dot(n_W);
}

GjkResult gjk_distance(const Polyhedron& A, const Pose& X_WA, const Polyhedron& B, const Pose& X_WB,
                       GjkWarmStart* warm, double abs_tol_m, double rel_tol) {
  const auto RAt = X_WA.linear().transpose();
  const auto RBt = X_WB.linear().transpose();
  int hint_a = warm && warm->valid ? warm->support_A : 0;
  int hint_b = warm && warm->valid ? warm->support_B : 0;
  auto support = [&](const Vector3& d_W) {  // support of A - B in direction d
    SV sv;
    sv.ia = hint_a = A.support_climb(RAt * d_W, hint_a);
    sv.ib = hint_b = B.support_climb(-(RBt * d_W), hint_b);
    sv.a = X_WA * A.vertices()[sv.ia];
    sv.b = X_WB * B.vertices()[sv.ib];
    sv.w = sv.a - sv.b;
    return sv;
  };
  GjkResult result;
  Simplex S;
  // dir: from A towards B. The first support point of A - B along it is near the origin.
  Vector3 dir = warm && warm->valid ? warm->direction_W
                                    : Vector3(X_WB * B.sphere_center_O() - X_WA * A.sphere_center_O());
  if (dir.squaredNorm() == 0) dir = Vector3::UnitX();
  // v = closest point of A - B to the origin; each iteration searches along -v.
  S.s[0] = support(dir);
  S.n = 1;
  S.lambda[0] = 1;
  Vector3 v = S.s[0].w;
  double lower = -std::numeric_limits<double>::infinity();
  bool overlap = false;
  int iter = 0;
  for (; iter < 100; ++iter) {
    const double vv = v.squaredNorm();
    if (vv <= 1e-30) {
      overlap = true;
      break;
    }
    const double vnorm = std::sqrt(vv);
    const SV s = support(-v);
    lower = std::max(lower, v.dot(s.w) / vnorm);
    const double gap = vnorm - lower;
    if (gap <= std::max(abs_tol_m, rel_tol * vnorm)) break;
    bool duplicate = false;
    for (int i = 0; i < S.n; ++i) duplicate = duplicate || (S.s[i].ia == s.ia && S.s[i].ib == s.ib);
    if (duplicate) break;
    Simplex previous = S;
    S.s[S.n++] = s;
    Vector3 v_new;
    if (!solve(S, v_new)) {
      overlap = true;
      break;
    }
    if (v_new.squaredNorm() >= vv * (1 - 1e-15)) {  // no progress: numerical floor reached
      S = previous;
      break;
    }
    v = v_new;
  }
  result.iterations = iter;
  if (overlap) {
    result.overlapping = true;
    result.distance_m = 0;
    result.lower_bound_m = 0;
    return result;
  }
  Vector3 pa = Vector3::Zero(), pb = Vector3::Zero();
  for (int i = 0; i < S.n; ++i) {
    pa += S.lambda[i] * S.s[i].a;
    pb += S.lambda[i] * S.s[i].b;
  }
  result.p_A_W = pa;
  result.p_B_W = pb;
  result.distance_m = (pb - pa).norm();
  result.lower_bound_m = std::max(0.0, lower);
  if (warm) {
    warm->direction_W = pb - pa;
    warm->support_A = S.s[0].ia;
    warm->support_B = S.s[0].ib;
    warm->valid = true;
  }
  return result;
}

}  // namespace teleprog::world
