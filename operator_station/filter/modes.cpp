#include "operator_station/filter/modes.h"

#include "common/geometry/rpy.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleprog::filter {

namespace {

constexpr double kTiny = 1e-12;

Vector3 unit_or(const Vector3& v, const Vector3& fallback) {
  const double n = v.norm();
  return n > kTiny ? Vector3(v / n) : fallback;
}

// A unit vector orthogonal to a (unit) a, for the degenerate frames (footnote 13).
Vector3 any_orthogonal(const Vector3& a) { return a.unitOrthogonal(); }

Matrix3 columns(const Vector3& x, const Vector3& y, const Vector3& z) {
  Matrix3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

bool finite(const Displacement& d) { return d.t.allFinite() && d.r.allFinite(); }

}  // namespace

ContactClass contact_class(world::ContactType type) {
  using world::ContactType;
  switch (type) {
    case ContactType::face_face: return ContactClass::plane;
    case ContactType::edge_face:
    case ContactType::face_edge:
    case ContactType::edge_edge_parallel: return ContactClass::line;
    case ContactType::vertex_face:
    case ContactType::face_vertex:
    case ContactType::edge_edge_crossing:
    case ContactType::vertex_edge:
    case ContactType::edge_vertex:
    case ContactType::vertex_vertex: return ContactClass::point;
  }
  return ContactClass::point;
}

const char* to_string(ContactClass c) {
  switch (c) {
    case ContactClass::point: return "point";
    case ContactClass::line: return "line";
    case ContactClass::plane: return "plane";
  }
  return "?";
}

const char* to_string(FilterStatus s) {
  switch (s) {
    case FilterStatus::ok: return "ok";
    case FilterStatus::frozen: return "frozen";
    case FilterStatus::no_constraint: return "no_constraint";
    case FilterStatus::conditions_unmet: return "conditions_unmet";
    case FilterStatus::invalid_input: return "invalid_input";
  }
  return "?";
}

// ---------------------------------------------------------------- §6.2

Displacement free_general(const Displacement& d) { return d; }
Displacement free_freeze_position(const Displacement& d) { return {Vector3::Zero(), d.r}; }
Displacement free_freeze_orientation(const Displacement& d) { return {d.t, Vector3::Zero()}; }

// ---------------------------------------------------------------- §6.3.6

Displacement slide_single(const Displacement& d_W, const Vector3& n_W, double epsilon_m,
                          bool* breaking) {
  const Vector3 n = unit_or(n_W, Vector3::UnitZ());
  const double tn = d_W.t.dot(n);
  Displacement out;
  if (tn < epsilon_m) {
    out.t = d_W.t - tn * n;  // Eq. 13, first case
    if (breaking) *breaking = false;
  } else {
    out.t = d_W.t;  // a decisive pull: the contact breaks
    if (breaking) *breaking = true;
  }
  out.r.setZero();  // Eq. 12: orientation fixed
  return out;
}

// ---------------------------------------------------------------- §6.3.7

double lambda(const Vector3& t_F, const Vector3& n_tilde_F, int axis, double epsilon_m,
              double zero_tolerance) {
  const double n = n_tilde_F[axis];
  const double t = t_F[axis];
  if (std::abs(n) <= zero_tolerance) return t;  // ñ_x = 0: unconstrained axis
  const double sgn = n > 0 ? 1.0 : -1.0;
  return t * sgn <= -epsilon_m ? t : 0.0;  // Eq. 14
}

Matrix3 sliding_filter_frame(const Vector3& t_W, const ConstraintSet& c, double zero_tolerance,
                             int* primary) {
  // Steps 1-2: the constrained direction ñ = -n closest to t.
  int p = 0;
  double best = -1e300;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double pi = t_W.dot(-c[i].n_W.normalized());
    if (pi > best) best = pi, p = static_cast<int>(i);
  }
  if (primary) *primary = p;
  const Vector3 np = -c[p].n_W.normalized();
  // Step 3: the second axis from the constrained direction least parallel to ñp.
  Vector3 y = Vector3::Zero();
  double best_sin = 0;
  for (std::size_t j = 0; j < c.size(); ++j) {
    if (static_cast<int>(j) == p) continue;
    const Vector3 cr = np.cross(-c[j].n_W.normalized());
    if (cr.norm() > best_sin) best_sin = cr.norm(), y = cr;
  }
  if (best_sin <= std::max(zero_tolerance, 1e-9)) y = any_orthogonal(np);
  y.normalize();
  const Vector3 x = y.cross(np).normalized();  // ((ñp x ñj) x ñp)*
  return columns(x, y, np);
}

Displacement slide_multi(const Displacement& d_W, const ConstraintSet& c, double epsilon_m,
                         double zero_tolerance, std::vector<char>* breaking) {
  Displacement out;
  if (breaking) breaking->assign(c.size(), 0);
  if (c.empty()) {
    out.t = d_W.t;
    return out;
  }
  const Matrix3 R_BF = sliding_filter_frame(d_W.t, c, zero_tolerance, nullptr);
  Vector3 t_F = R_BF.transpose() * d_W.t;  // step 4
  for (const Constraint& ci : c) {         // step 5
    const Vector3 n_tilde_F = R_BF.transpose() * (-ci.n_W.normalized());
    Vector3 filtered;
    for (int k = 0; k < 3; ++k) filtered[k] = lambda(t_F, n_tilde_F, k, epsilon_m, zero_tolerance);
    t_F = filtered;
  }
  out.t = R_BF * t_F;  // step 6
  if (breaking) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      (*breaking)[i] = out.t.dot(c[i].n_W.normalized()) > zero_tolerance ? 1 : 0;
    }
  }
  return out;
}

// ---------------------------------------------------------------- §6.3.8

Matrix3 tangential_frame(const Vector3& p_W, const Vector3& n_W) {
  const Vector3 pu = p_W.normalized();
  Vector3 a = p_W.cross(n_W);
  if (a.norm() <= 1e-9 * p_W.norm() * std::max(1.0, n_W.norm())) {
    a = p_W.cross(any_orthogonal(pu));  // footnote 13
  }
  const Vector3 x = a.cross(p_W).normalized();  // ((p x n) x p)*
  const Vector3 y = (-a).normalized();          // (-p x n)*
  const Vector3 z = -pu;                        // (-p)*
  return columns(x, y, z);
}

Vector3 contact_rotation(const Displacement& d_W, const Vector3& p_W, const Matrix3& R_BT,
                         double max_step_rad) {
  const double L = p_W.norm();
  const Vector3 t_T = R_BT.transpose() * d_W.t;
  const Vector3 r_T = geometry::map_rpy(R_BT, d_W.r);  // the wrist rotation in T's axes
  Vector3 r_C(0, 0, r_T.z());                           // (a): rotation about z_T
  if (d_W.t.dot(p_W) >= -1e-12 * d_W.t.norm() * L) {   // Eq. 17 (chord tolerance only)
    r_C.x() = -t_T.y() / L;                             // Eq. 18
    r_C.y() = t_T.x() / L;                              // Eq. 16
  }
  for (int k = 0; k < 3; ++k) r_C[k] = std::clamp(r_C[k], -max_step_rad, max_step_rad);
  return r_C;
}

Matrix3 pivot_filter_frame(const Constraint& c, ContactClass cls) {
  const Vector3 n = c.n_W.normalized();
  switch (cls) {
    case ContactClass::point: return Matrix3::Identity();
    case ContactClass::line: {
      Vector3 e = c.e_W;
      if (e.norm() <= kTiny) e = any_orthogonal(n);
      // Eq. 19 {e x n, e, n}; frame_from_y_z orthogonalises e against n.
      const Matrix3 R = geometry::frame_from_y_z(e - e.dot(n) * n, n);
      return R;
    }
    case ContactClass::plane: {
      Vector3 y = c.p_EoC_W.cross(n);  // (p x n)*
      if (y.norm() <= 1e-9 * std::max(1.0, c.p_EoC_W.norm())) y = any_orthogonal(n);
      y.normalize();
      const Vector3 x = y.cross(n).normalized();  // ((p x n) x n)*
      return columns(x, y, n);                    // Eq. 22
    }
  }
  return Matrix3::Identity();
}

Displacement wrist_motion_from_contact_rotation(const Matrix3& R_BF, const Vector3& r_F,
                                                const Vector3& p_W) {
  // A.3: the rotation in B's axes; A.4: displacement of the wrist point (at -p from the contact
  // point) when a B-aligned frame at the contact point rotates by r_B.
  const Vector3 r_B = geometry::map_rpy(R_BF.transpose(), r_F);
  return geometry::displace_point(Displacement{Vector3::Zero(), r_B}, -p_W);
}

Vector3 tilt_pivot(const Constraint& c, const Vector3& r_W) {
  // A point x of the patch moves along n at n . (r x (x - q)) = (x - q) . (n x r): every corner
  // lifts (or stays) when q minimises x . (n x r). Corners within a micrometre of the minimum
  // form the pivot edge; its midpoint is the pivot.
  const Vector3 u = c.n_W.normalized().cross(r_W);
  if (!(u.norm() > 1e-15)) return c.p_EoC_W;
  const Vector3 u_hat = u.normalized();
  const world::ContactPatch& patch = c.patch_EoP_W;
  double lo = std::numeric_limits<double>::infinity();
  for (int i = 0; i < patch.size; ++i) lo = std::min(lo, patch.corners[static_cast<std::size_t>(i)].dot(u_hat));
  Vector3 q = Vector3::Zero();
  int n = 0;
  for (int i = 0; i < patch.size; ++i) {
    const Vector3& x = patch.corners[static_cast<std::size_t>(i)];
    if (x.dot(u_hat) <= lo + 1e-6) q += x, ++n;
  }
  return q / n;
}

Displacement pivot_single(const Displacement& d_W, const Constraint& c, const FilterParams& p,
                          bool* ok) {
  const Vector3& pv = c.p_EoC_W;
  if (!(pv.norm() > 1e-9) || !finite(d_W)) {
    if (ok) *ok = false;
    return {};
  }
  const Matrix3 R_BC = tangential_frame(pv, c.n_W);                       // Eq. 15
  const Vector3 r_C = contact_rotation(d_W, pv, R_BC, p.max_pivot_step_rad);  // Eq. 18
  const ContactClass cls = contact_class(c.type);
  const Matrix3 R_BF = pivot_filter_frame(c, cls);
  const Matrix3 R_CF = R_BC.transpose() * R_BF;
  Vector3 r_F = geometry::map_rpy(R_CF, r_C);  // C -> F (A.3)
  if (cls == ContactClass::line) {
    r_F.x() = upsilon(r_F.x(), p.pivot_threshold_rad);  // Eq. 20
  } else if (cls == ContactClass::plane) {
    r_F.x() = upsilon(r_F.x(), p.pivot_threshold_rad);  // Eq. 23
    r_F.y() = upsilon(r_F.y(), p.pivot_threshold_rad);
    if ((r_F.x() != 0 || r_F.y() != 0) && c.patch_EoP_W.size > 0) {
      // A decisive tilt lowers the contact order: MO turns about the patch's edge (or corner)
      // on the side that lifts, the §5.7 tumble, not about the centroid (half the face would
      // go into the surface and the world step would stop it at once).
      if (ok) *ok = true;
      return wrist_motion_from_contact_rotation(R_BF, r_F, tilt_pivot(c, geometry::map_rpy(R_BF.transpose(), r_F)));
    }
  }
  if (ok) *ok = true;
  return wrist_motion_from_contact_rotation(R_BF, r_F, pv);
}

// ---------------------------------------------------------------- §6.3.9

int two_contact_primary(const ConstraintSet& c, double parallel_tolerance_rad, const char** why) {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return -1;
  };
  if (c.size() != 2) return fail("two-contact pivot needs exactly two constraints");
  const bool f0 = c[0].type == world::ContactType::face_face;
  const bool f1 = c[1].type == world::ContactType::face_face;
  if (!f0 && !f1) return fail("two-contact pivot needs one face/face contact");
  if (f0 && f1) return fail("both contacts are face/face: the primary must be of lower order");
  const int primary = f0 ? 1 : 0;
  const Constraint& cp = c[primary];
  const Vector3 ns = c[1 - primary].n_W.normalized();
  if (contact_class(cp.type) == ContactClass::line) {
    const Vector3 e = cp.e_W.normalized();
    if (e.cross(ns).norm() > std::sin(parallel_tolerance_rad)) {
      return fail("line primary contact: the edge is not parallel to the secondary normal");
    }
  }
  if (cp.n_W.normalized().cross(ns).norm() <= std::sin(parallel_tolerance_rad)) {
    return fail("the primary and secondary normals are parallel");
  }
  if (!(cp.p_EoC_W.norm() > 1e-9)) return fail("the primary contact point is at the wrist");
  if (why) *why = "";
  return primary;
}

Matrix3 normal_pair_frame(const Vector3& n_p_W, const Vector3& n_s_W) {
  const Vector3 ns = n_s_W.normalized();
  const Vector3 y = n_p_W.cross(ns).normalized();  // (np x ns)*
  const Vector3 x = y.cross(ns).normalized();      // ((np x ns) x ns)*
  return columns(x, y, ns);
}

Displacement pivot_two(const Displacement& d_W, const ConstraintSet& c, const FilterParams& p,
                       bool* ok, const char** why) {
  const int primary = two_contact_primary(c, p.parallel_tolerance_rad, why);
  if (primary < 0 || !finite(d_W)) {
    if (ok) *ok = false;
    return {};
  }
  const Constraint& cp = c[primary];
  const Constraint& cs = c[1 - primary];
  const Matrix3 R_BC = tangential_frame(cp.p_EoC_W, cp.n_W);
  const Vector3 r_C = contact_rotation(d_W, cp.p_EoC_W, R_BC, p.max_pivot_step_rad);  // Eq. 18
  const Matrix3 R_BF = normal_pair_frame(cp.n_W, cs.n_W);                              // Eq. 24
  const Vector3 r_F = geometry::map_rpy(R_BC.transpose() * R_BF, r_C);
  const Vector3 r_F_filtered(0, 0, r_F.z());  // Eq. 25
  if (ok) *ok = true;
  return wrist_motion_from_contact_rotation(R_BF, r_F_filtered, cp.p_EoC_W);
}

// ---------------------------------------------------------------- §6.4

double push_angle(const Vector3& t_W, const Matrix3& R_BP) {
  const Vector3 t_P = R_BP.transpose() * t_W;
  return std::atan2(t_P.x(), -t_P.z());
}

Displacement push_single(const Displacement& d_W, const PushGeometry& g, const FilterParams& p,
                         bool* ok) {
  const Vector3 np = g.n_p_W.normalized(), ns = g.n_s_W.normalized();
  const double phi = std::atan(g.mu);
  const double alpha_min = p.alpha_min_rad < 0 ? phi : p.alpha_min_rad;
  const double alpha = std::acos(std::clamp(np.dot(ns), -1.0, 1.0));  // Eq. 27
  if (!(alpha > alpha_min) || np.cross(ns).norm() <= 1e-9 || !finite(d_W)) {
    if (ok) *ok = false;
    return {};
  }
  if (ok) *ok = true;
  const Matrix3 R_BP = normal_pair_frame(np, ns);  // Eq. 26
  const double theta = push_angle(d_W.t, R_BP);
  Displacement out;
  if (phi < theta && theta < 0.5 * M_PI) {  // Eq. 29: outside the friction cone, below, forward
    const Vector3 t_P = R_BP.transpose() * d_W.t;
    out.t = t_P.x() * R_BP.col(0);  // along the sliding direction d_s
  }
  return out;
}

Displacement push_multi(const Displacement& d_W, const PushGeometry& g, const ConstraintSet& others,
                        const FilterParams& p, bool* ok) {
  Displacement out = push_single(d_W, g, p, ok);
  if (out.t.isZero(0.0) || others.empty()) return out;
  const Vector3 ns = g.n_s_W.normalized();
  int blocking = 0;
  Vector3 line = Vector3::Zero();
  for (const Constraint& c : others) {
    const Vector3 n = c.n_W.normalized();
    if (out.t.dot(n) < p.surface_tension_m) {  // enters it, or leaves by less than ε (Eq. 13)
      ++blocking;
      line = ns.cross(n);
    }
  }
  if (blocking == 0) return out;
  if (blocking > 1 || line.norm() <= 1e-9) {
    out.t.setZero();
    return out;
  }
  line.normalize();
  out.t = out.t.dot(line) * line;  // slide the pushed object along the edge n_s x n_j
  // The projection is tangent to both planes; any other constraint it enters stops it.
  for (const Constraint& c : others) {
    if (out.t.dot(c.n_W.normalized()) < -p.zero_tolerance) out.t.setZero();
  }
  return out;
}

}  // namespace teleprog::filter
