#include "operator_station/world/contact.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace teleprog::world {

const char* to_string(FeatureType t) {
  switch (t) {
    case FeatureType::vertex: return "vertex";
    case FeatureType::edge: return "edge";
    case FeatureType::face: return "face";
  }
  return "?";
}

const char* to_string(ContactType t) {
  switch (t) {
    case ContactType::vertex_face: return "vertex/face";
    case ContactType::face_vertex: return "face/vertex";
    case ContactType::edge_face: return "edge/face";
    case ContactType::face_edge: return "face/edge";
    case ContactType::face_face: return "face/face";
    case ContactType::edge_edge_crossing: return "edge/edge (crossing)";
    case ContactType::edge_edge_parallel: return "edge/edge (parallel)";
    case ContactType::vertex_edge: return "vertex/edge";
    case ContactType::edge_vertex: return "edge/vertex";
    case ContactType::vertex_vertex: return "vertex/vertex";
  }
  return "?";
}

namespace {

std::string feature_name(const Feature& f) {
  std::string s = f.type != FeatureType::face && f.convexity != Convexity::convex
                      ? std::string(to_string(f.convexity)) + "-"
                      : std::string();
  return s + to_string(f.type);
}

Convexity convexity_of(const Polyhedron& P, FeatureType type, int index) {
  if (type == FeatureType::edge) return P.edges()[index].convexity;
  if (type == FeatureType::vertex) return P.vertex_convexity(index);
  return Convexity::convex;
}

Feature make_feature(const Polyhedron& P, FeatureType type, int index) {
  Feature f;
  f.type = type;
  f.index = index;
  f.convexity = convexity_of(P, type, index);
  return f;
}

Vector3 centroid_O(const Polyhedron& P, const Feature& f) {
  switch (f.type) {
    case FeatureType::vertex: return P.vertices()[f.index];
    case FeatureType::edge: return P.edge_midpoint(f.index);
    case FeatureType::face: return P.faces()[f.index].centroid_O;
  }
  return Vector3::Zero();
}

Vector3 normal_O(const Polyhedron& P, const Feature& f) {
  switch (f.type) {
    case FeatureType::vertex: return P.vertex_normal(f.index);
    case FeatureType::edge: return P.edge_normal(f.index);
    case FeatureType::face: return P.faces()[f.index].normal_O;
  }
  return Vector3::UnitZ();
}

// cos and sin of the angle tolerance, computed once per distinct value: every contact of every
// world step asks for them.
struct AngleBounds {
  double cos = 1, sin = 0;
};
const AngleBounds& angle_bounds(double angle_rad) {
  thread_local double angle = std::numeric_limits<double>::quiet_NaN();
  thread_local AngleBounds bounds;
  if (!(angle_rad == angle)) {
    angle = angle_rad;
    bounds.cos = std::cos(angle_rad);
    bounds.sin = std::sin(angle_rad);
  }
  return bounds;
}

Vector3 toward(const Vector3& n, const Vector3& u) { return n.dot(u) < 0 ? Vector3(-n) : n; }

// The plane of the environment face a face/face overlap is computed in: origin o, unit normal n,
// in-plane axes u, v with u x v = n, so 2D cross products carry the sign of 3D ones about n.
// Those of face F of a polyhedron posed at X_WO: the face's centroid and axes (Face::u_O, v_O),
// in which its loop is Face::loop_2d whatever the pose.
struct FacePlane {
  Vector3 o, n, u, v;
  FacePlane(const Face& F, const Pose& X_WO)
      : o(X_WO * F.centroid_O), n(X_WO.linear() * F.normal_O), u(X_WO.linear() * F.u_O), v(X_WO.linear() * F.v_O) {}
  Eigen::Vector2d to_2d(const Vector3& p) const { return {u.dot(p - o), v.dot(p - o)}; }
  Vector3 to_3d(const Eigen::Vector2d& q) const { return o + q.x() * u + q.y() * v; }
};

using Vector2 = Eigen::Vector2d;

double cross_2d(const Vector2& a, const Vector2& b) { return a.x() * b.y() - a.y() * b.x(); }

// At most kMaxPatch corners of a convex polygon (n points) in plane P: all of them, or those that
// support it in kMaxPatch evenly spread in-plane directions.
void patch_of(const Vector2* poly, int n, const FacePlane& P, ContactPatch* patch) {
  patch->size = 0;
  if (n <= kMaxPatch) {
    for (int i = 0; i < n; ++i) patch->corners[static_cast<std::size_t>(patch->size++)] = P.to_3d(poly[i]);
    return;
  }
  int last = -1;  // clipping may repeat corners
  for (int k = 0; k < kMaxPatch; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / kMaxPatch;
    const Vector2 d(std::cos(a), std::sin(a));
    int best = 0;
    for (int i = 1; i < n; ++i) {
      if (poly[i].dot(d) > poly[best].dot(d)) best = i;
    }
    if (best != last) patch->corners[static_cast<std::size_t>(patch->size++)] = P.to_3d(poly[best]);
    last = best;
  }
}

// Sutherland-Hodgman step: the part of convex polygon `in` (n points) on the inner (left) side of
// the line through a along ab, into `out` (room for `capacity` points); returns its size (at most
// n + 1 in exact arithmetic; rounding at nearly coincident corners can add more), or -1 when it
// would not fit.
int clip_by_edge(const Vector2* in, int n, const Vector2& a, const Vector2& ab, Vector2* out, int capacity) {
  int m = 0;
  double sp = cross_2d(ab, in[0] - a);
  for (int k = 0; k < n; ++k) {  // edge p -> q (no modulo: it costs a division)
    const Vector2& p = in[k];
    const Vector2& q = in[k + 1 < n ? k + 1 : 0];
    const double sq = cross_2d(ab, q - a);
    if (m + 2 > capacity) return -1;
    if (sp >= 0) out[m++] = p;
    if ((sp >= 0) != (sq >= 0)) out[m++] = p + (q - p) * (sp / (sp - sq));
    sp = sq;
  }
  return m;
}

// Every point of `poly` (n points) lies on the inner side of every edge of `clip`.
bool inside(const Vector2* poly, int n, const Vector2* clip, int clip_n) {
  for (int i = 0; i < clip_n; ++i) {
    const Vector2& a = clip[i];
    const Vector2 ab = clip[i + 1 < clip_n ? i + 1 : 0] - a;
    for (int k = 0; k < n; ++k) {
      if (cross_2d(ab, poly[k] - a) < 0) return false;
    }
  }
  return true;
}

// Centroid and polygon of the overlap of two convex faces given in plane P (the environment face's
// plane, `clip` counter-clockwise about P.n). `poly` holds the subject (n points) on entry; `poly`
// and `scratch` have room for `capacity` points each. False when the overlap is degenerate (or
// rounding made it too large for the buffers): the caller keeps the face centroid.
bool overlap_centroid(Vector2* poly, int n, Vector2* scratch, int capacity, const Vector2* clip, int clip_n,
                      const FacePlane& P, Vector3& centroid, ContactPatch* patch) {
  // A subject inside the clip polygon (a small face resting on a larger one, the usual case) is
  // its own overlap: clipping would copy it through every pass unchanged.
  if (!inside(poly, n, clip, clip_n)) {
    for (int i = 0; i < clip_n && n > 0; ++i) {
      const Vector2& a = clip[i];
      n = clip_by_edge(poly, n, a, clip[i + 1 < clip_n ? i + 1 : 0] - a, scratch, capacity);
      std::swap(poly, scratch);
    }
  }
  if (n < 3) return false;
  Vector2 c = Vector2::Zero();
  double area = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const double w = cross_2d(poly[i] - poly[0], poly[i + 1] - poly[0]);
    c += w * (poly[0] + poly[i] + poly[i + 1]) / 3.0;
    area += w;
  }
  if (std::abs(area) <= 1e-18) return false;
  centroid = P.to_3d(c / area);
  patch_of(poly, n, P, patch);
  return true;
}

}  // namespace

std::string describe(const Feature& f1, const Feature& f2) {
  return feature_name(f1) + "/" + feature_name(f2);
}

Constraint make_constraint(const Contact& c, const Vector3& p_WoEo_W) {
  Constraint k;
  k.f1 = c.f1.type;
  k.f2 = c.f2.type;
  k.p_EoC_W = c.p_W - p_WoEo_W;
  k.n_W = c.n_W;
  k.e_W = c.e_W;
  k.type = c.type;
  k.object1 = c.f1.object;
  k.object2 = c.f2.object;
  k.patch_EoP_W.size = c.patch_W.size;
  for (int i = 0; i < c.patch_W.size; ++i) {
    k.patch_EoP_W.corners[static_cast<std::size_t>(i)] = c.patch_W.corners[static_cast<std::size_t>(i)] - p_WoEo_W;
  }
  return k;
}

Feature support_feature(const Polyhedron& P, const Pose& X_WP, const Vector3& u_W,
                        const ContactTolerances& tol, double* misalignment, int* start_vertex) {
  const Vector3 u = X_WP.linear().transpose() * u_W;
  const int n = static_cast<int>(P.vertices().size());
  const int v = start_vertex ? P.support_climb(u, *start_vertex >= 0 && *start_vertex < n ? *start_vertex : 0)
                             : P.support(u);
  if (start_vertex) *start_vertex = v;
  double best_cos = -2;
  int best_face = -1;
  for (int f : P.vertex_faces(v)) {
    const double c = P.faces()[f].normal_O.dot(u);
    if (c > best_cos) best_cos = c, best_face = f;
  }
  const AngleBounds& bound = angle_bounds(tol.angle_rad);
  if (best_face >= 0 && best_cos >= bound.cos) {
    if (misalignment) *misalignment = std::acos(std::min(1.0, best_cos));
    return make_feature(P, FeatureType::face, best_face);
  }
  double best_drop = 2;
  int best_edge = -1;
  for (int e : P.vertex_edges(v)) {
    const int w = P.edges()[e].v0 == v ? P.edges()[e].v1 : P.edges()[e].v0;
    const Vector3 d = P.vertices()[v] - P.vertices()[w];
    const double drop = d.dot(u) / d.norm();  // sine of the edge's tilt out of the tangent plane
    if (drop < best_drop) best_drop = drop, best_edge = e;
  }
  if (best_edge >= 0 && best_drop <= bound.sin) {
    if (misalignment) *misalignment = std::asin(std::clamp(best_drop, 0.0, 1.0));
    return make_feature(P, FeatureType::edge, best_edge);
  }
  if (misalignment) *misalignment = 0;
  return make_feature(P, FeatureType::vertex, v);
}

Feature located_feature(const Polyhedron& P, const Pose& X_WP, const Vector3& p_W,
                        const Vector3& u_W, const ContactTolerances& tol, double* misalignment) {
  const Vector3 p = X_WP.inverse() * p_W;
  const Vector3 u = X_WP.linear().transpose() * u_W;
  const auto& V = P.vertices();
  FeatureType type = FeatureType::face;
  int index = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < V.size(); ++i) {
    const double d = (V[i] - p).norm();
    if (d < best) best = d, index = static_cast<int>(i), type = FeatureType::vertex;
  }
  if (best > tol.locate_m) {
    double best_edge = std::numeric_limits<double>::infinity();
    int edge = -1;
    for (std::size_t e = 0; e < P.edges().size(); ++e) {
      Vector3 a, b;
      const double d2 = closest_points_segments(V[P.edges()[e].v0], V[P.edges()[e].v1], p, p, a, b);
      if (d2 < best_edge) best_edge = d2, edge = static_cast<int>(e);
    }
    best_edge = std::sqrt(best_edge);
    if (best_edge <= tol.locate_m) {
      type = FeatureType::edge, index = edge, best = best_edge;
    } else {
      double best_face = std::numeric_limits<double>::infinity();
      int face = -1;
      for (std::size_t f = 0; f < P.faces().size(); ++f) {
        const Face& F = P.faces()[f];
        const double d = std::abs(F.normal_O.dot(p) - F.offset_m);
        if (d >= best_face) continue;
        bool inside = true;
        for (std::size_t i = 0; i < F.loop.size() && inside; ++i) {
          const Vector3& a = V[F.loop[i]];
          const Vector3& b = V[F.loop[(i + 1) % F.loop.size()]];
          inside = (b - a).cross(p - a).dot(F.normal_O) >= -tol.locate_m * (b - a).norm();
        }
        if (inside) best_face = d, face = static_cast<int>(f);
      }
      if (face >= 0 && best_face < std::min(best, best_edge)) {
        type = FeatureType::face, index = face;
      } else if (best_edge < best) {
        type = FeatureType::edge, index = edge;
      }
    }
  }
  if (misalignment) *misalignment = 0;
  const double cos_tol = angle_bounds(tol.angle_rad).cos, sin_tol = angle_bounds(tol.angle_rad).sin;
  if (type == FeatureType::vertex) {
    double best_cos = -2;
    int best_face = -1;
    for (int f : P.vertex_faces(index)) {
      const double c = P.faces()[f].normal_O.dot(u);
      if (c > best_cos) best_cos = c, best_face = f;
    }
    if (best_cos >= cos_tol) {
      if (misalignment) *misalignment = std::acos(std::min(1.0, best_cos));
      return make_feature(P, FeatureType::face, best_face);
    }
    double best_drop = 2;
    int best_edge = -1;
    for (int e : P.vertex_edges(index)) {
      const Vector3 d = P.edge_direction(e);
      const double drop = std::abs(d.dot(u));
      if (drop < best_drop) best_drop = drop, best_edge = e;
    }
    if (best_drop <= sin_tol) {
      if (misalignment) *misalignment = std::asin(best_drop);
      return make_feature(P, FeatureType::edge, best_edge);
    }
  } else if (type == FeatureType::edge) {
    const Edge& E = P.edges()[index];
    const double cl = P.faces()[E.face_left].normal_O.dot(u);
    const double cr = P.faces()[E.face_right].normal_O.dot(u);
    if (std::max(cl, cr) >= cos_tol) {
      if (misalignment) *misalignment = std::acos(std::min(1.0, std::max(cl, cr)));
      return make_feature(P, FeatureType::face, cl >= cr ? E.face_left : E.face_right);
    }
  } else if (misalignment) {
    *misalignment = std::acos(std::clamp(P.faces()[index].normal_O.dot(u), -1.0, 1.0));
  }
  return make_feature(P, type, index);
}

Contact make_contact(const Polyhedron& M, const Pose& X_WM, const Feature& f1, const Polyhedron& O,
                     const Pose& X_WO, const Feature& f2, const Vector3& u_W, double distance_m,
                     const Vector3& pivot_W, const ContactTolerances& tol) {
  Contact c;
  c.f1 = f1;
  c.f2 = f2;
  c.distance_m = distance_m;
  c.pivot_W = pivot_W;
  c.c1_W = X_WM * centroid_O(M, f1);
  c.c2_W = X_WO * centroid_O(O, f2);
  const Vector3 n1 = X_WM.linear() * normal_O(M, f1);
  const Vector3 n2 = X_WO.linear() * normal_O(O, f2);
  const Vector3 e1 = f1.type == FeatureType::edge ? Vector3(X_WM.linear() * M.edge_direction(f1.index))
                                                  : Vector3::Zero();
  const Vector3 e2 = f2.type == FeatureType::edge ? Vector3(X_WO.linear() * O.edge_direction(f2.index))
                                                  : Vector3::Zero();
  using F = FeatureType;
  const F t1 = f1.type, t2 = f2.type;
  if (t1 == F::vertex && t2 == F::face) c.type = ContactType::vertex_face;
  else if (t1 == F::face && t2 == F::vertex) c.type = ContactType::face_vertex;
  else if (t1 == F::edge && t2 == F::face) c.type = ContactType::edge_face;
  else if (t1 == F::face && t2 == F::edge) c.type = ContactType::face_edge;
  else if (t1 == F::face && t2 == F::face) c.type = ContactType::face_face;
  else if (t1 == F::vertex && t2 == F::edge) c.type = ContactType::vertex_edge;
  else if (t1 == F::edge && t2 == F::vertex) c.type = ContactType::edge_vertex;
  else if (t1 == F::vertex && t2 == F::vertex) c.type = ContactType::vertex_vertex;
  else {
    c.type = e1.cross(e2).norm() <= angle_bounds(tol.angle_rad).sin ? ContactType::edge_edge_parallel
                                                              : ContactType::edge_edge_crossing;
  }
  // §6.3.2: the higher-order feature dominates, ties go to the environment feature, and the
  // edge/edge point contact takes the cross product of the edge directions. Directed to MO.
  switch (c.type) {
    case ContactType::face_face:
    case ContactType::vertex_face:
    case ContactType::edge_face: c.n_W = n2; break;
    case ContactType::face_vertex:
    case ContactType::face_edge: c.n_W = -n1; break;
    case ContactType::edge_edge_parallel:
    case ContactType::vertex_vertex:
    case ContactType::vertex_edge: c.n_W = toward(n2, u_W); break;
    case ContactType::edge_vertex: c.n_W = toward(-n1, u_W); break;
    case ContactType::edge_edge_crossing: c.n_W = toward(e1.cross(e2).normalized(), u_W); break;
  }
  c.e_W = f2.type == F::edge ? e2 : e1;
  // Contact point: centroid of the lower-order feature; equal orders use the overlap.
  if (order(t1) < order(t2)) {
    c.p_W = c.c1_W;
  } else if (order(t2) < order(t1)) {
    c.p_W = c.c2_W;
  } else if (c.type == ContactType::face_face) {
    c.p_W = c.c1_W;
    const Face& A = M.faces()[f1.index];
    const Face& B = O.faces()[f2.index];
    if (A.convex_polygon && B.convex_polygon) {
      // MO's face projected on the environment face's plane (subject), clipped by the
      // environment face, in 2D. Small faces use the stack, larger ones scratch buffers reused
      // across calls (no allocation once they have grown).
      const FacePlane plane(B, X_WO);
      const int ns = static_cast<int>(A.loop.size()), nc = static_cast<int>(B.loop.size());
      // Room for twice the exact bound (ns + nc) in each of the two buffers.
      const int capacity = 2 * (ns + nc);
      constexpr int kSmall = 16;
      std::array<Vector2, 2 * 2 * kSmall> small;
      thread_local std::vector<Vector2> large;
      Vector2* buf = small.data();
      if (ns + nc > kSmall) {
        large.resize(2 * static_cast<std::size_t>(capacity));
        buf = large.data();
      }
      Vector2* subject = buf;
      Vector2* scratch = buf + capacity;
      for (int i = 0; i < ns; ++i) subject[i] = plane.to_2d(X_WM * M.vertices()[A.loop[i]]);
      Vector3 centroid;
      if (overlap_centroid(subject, ns, scratch, capacity, B.loop_2d.data(), nc, plane, centroid, &c.patch_W)) {
        c.p_W = centroid + n2 * n2.dot(c.c1_W - centroid);
        // The polygon on MO's face, like the contact point (it was clipped on the environment's).
        for (int i = 0; i < c.patch_W.size; ++i) {
          Vector3& q = c.patch_W.corners[static_cast<std::size_t>(i)];
          q += n2 * n2.dot(c.c1_W - q);
        }
      }
    }
  } else if (c.type == ContactType::edge_edge_parallel) {
    const Vector3 a0 = X_WM * M.vertices()[M.edges()[f1.index].v0];
    const Vector3 a1 = X_WM * M.vertices()[M.edges()[f1.index].v1];
    const Vector3 b0 = X_WO * O.vertices()[O.edges()[f2.index].v0];
    const Vector3 b1 = X_WO * O.vertices()[O.edges()[f2.index].v1];
    const double len = (a1 - a0).norm();
    const double tb0 = (b0 - a0).dot(e1), tb1 = (b1 - a0).dot(e1);
    const double lo = std::max(0.0, std::min(tb0, tb1)), hi = std::min(len, std::max(tb0, tb1));
    c.p_W = lo <= hi ? Vector3(a0 + e1 * ((lo + hi) / 2)) : c.c1_W;
  } else if (c.type == ContactType::edge_edge_crossing) {
    Vector3 pa, pb;
    closest_points_segments(X_WM * M.vertices()[M.edges()[f1.index].v0],
                            X_WM * M.vertices()[M.edges()[f1.index].v1],
                            X_WO * O.vertices()[O.edges()[f2.index].v0],
                            X_WO * O.vertices()[O.edges()[f2.index].v1], pa, pb);
    c.p_W = pa;
  } else {
    c.p_W = c.c1_W;
  }
  switch (c.type) {
    case ContactType::face_face:
      c.misalignment_rad = std::acos(std::clamp(-n1.dot(n2), -1.0, 1.0));
      break;
    case ContactType::edge_face: c.misalignment_rad = std::asin(std::min(1.0, std::abs(e1.dot(n2)))); break;
    case ContactType::face_edge: c.misalignment_rad = std::asin(std::min(1.0, std::abs(n1.dot(e2)))); break;
    case ContactType::edge_edge_parallel:
      c.misalignment_rad = std::asin(std::min(1.0, e1.cross(e2).norm()));
      break;
    default: c.misalignment_rad = 0;
  }
  return c;
}

namespace {

// Within `group` (contacts sharing the feature on the `same` side), faces on the other side that
// meet at a concave vertex (>= 3 faces) or a concave edge (2 faces). Returns true and the merged
// feature when found, with the indices merged.
bool find_concave(const Polyhedron& P, const std::vector<int>& faces, Feature& merged,
                  std::vector<int>& used) {
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (int w : P.faces()[faces[i]].loop) {
      if (P.vertex_convexity(w) != Convexity::concave) continue;
      std::vector<int> around;
      for (std::size_t j = 0; j < faces.size(); ++j) {
        const auto& loop = P.faces()[faces[j]].loop;
        if (std::find(loop.begin(), loop.end(), w) != loop.end()) around.push_back(static_cast<int>(j));
      }
      if (around.size() >= 3) {
        merged = make_feature(P, FeatureType::vertex, w);
        used = around;
        return true;
      }
    }
  }
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (std::size_t j = i + 1; j < faces.size(); ++j) {
      for (int e : P.faces()[faces[i]].edges) {
        const Edge& E = P.edges()[e];
        if (E.convexity != Convexity::concave) continue;
        if (E.face_left == faces[j] || E.face_right == faces[j]) {
          merged = make_feature(P, FeatureType::edge, e);
          used = {static_cast<int>(i), static_cast<int>(j)};
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace

void merge_concave_contacts(const Polyhedron& M, const Pose& X_WM, const Polyhedron& O,
                            const Pose& X_WO, const ContactTolerances& tol,
                            std::vector<Contact>& contacts) {
  // Duplicates first.
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    for (std::size_t j = contacts.size(); j-- > i + 1;) {
      if (contacts[i].f1 == contacts[j].f1 && contacts[i].f2 == contacts[j].f2) {
        contacts.erase(contacts.begin() + static_cast<long>(j));
      }
    }
  }
  for (int side = 0; side < 2; ++side) {  // 0: concave environment feature, 1: concave MO feature
    for (bool merged_any = true; merged_any;) {
      merged_any = false;
      for (std::size_t i = 0; i < contacts.size() && !merged_any; ++i) {
        const Feature& key = side == 0 ? contacts[i].f1 : contacts[i].f2;
        if (key.type == FeatureType::face) continue;
        std::vector<int> members, faces;
        for (std::size_t j = 0; j < contacts.size(); ++j) {
          const Feature& k2 = side == 0 ? contacts[j].f1 : contacts[j].f2;
          const Feature& other = side == 0 ? contacts[j].f2 : contacts[j].f1;
          if (k2 == key && other.type == FeatureType::face) {
            members.push_back(static_cast<int>(j));
            faces.push_back(other.index);
          }
        }
        if (faces.size() < 2) continue;
        Feature merged;
        std::vector<int> used;
        if (!find_concave(side == 0 ? O : M, faces, merged, used)) continue;
        merged.object = side == 0 ? contacts[members[0]].f2.object : contacts[members[0]].f1.object;
        Vector3 u = Vector3::Zero();
        double d = std::numeric_limits<double>::infinity();
        for (int k : used) {
          u += contacts[members[k]].n_W;
          d = std::min(d, contacts[members[k]].distance_m);
        }
        const Feature f1 = side == 0 ? key : merged;
        const Feature f2 = side == 0 ? merged : key;
        Contact c = make_contact(M, X_WM, f1, O, X_WO, f2, u.normalized(), d,
                                 contacts[members[used[0]]].pivot_W, tol);
        // An edge that crosses a groove touches its two faces at different points: not merged.
        if (f1.type == FeatureType::edge && f2.type == FeatureType::edge &&
            c.type != ContactType::edge_edge_parallel) {
          continue;
        }
        std::vector<int> drop;
        for (int k : used) drop.push_back(members[k]);
        std::sort(drop.rbegin(), drop.rend());
        for (int k : drop) contacts.erase(contacts.begin() + k);
        contacts.push_back(c);
        merged_any = true;
      }
    }
  }
}

Pose realignment(const Polyhedron& M, const Pose& X_WM, const Polyhedron& O, const Pose& X_WO,
                 const Contact& c) {
  Vector3 from = Vector3::Zero(), to = Vector3::Zero();
  const auto n_face = [](const Polyhedron& P, const Pose& X, int f) {
    return Vector3(X.linear() * P.faces()[f].normal_O);
  };
  const auto e_dir = [](const Polyhedron& P, const Pose& X, int e) {
    return Vector3(X.linear() * P.edge_direction(e));
  };
  switch (c.type) {
    case ContactType::face_face:
      from = n_face(M, X_WM, c.f1.index);
      to = -n_face(O, X_WO, c.f2.index);
      break;
    case ContactType::edge_face: {
      from = e_dir(M, X_WM, c.f1.index);
      const Vector3 n = n_face(O, X_WO, c.f2.index);
      to = (from - n * n.dot(from)).normalized();
      break;
    }
    case ContactType::face_edge: {
      from = n_face(M, X_WM, c.f1.index);
      const Vector3 e = e_dir(O, X_WO, c.f2.index);
      to = (from - e * e.dot(from)).normalized();
      break;
    }
    case ContactType::edge_edge_parallel: {
      from = e_dir(M, X_WM, c.f1.index);
      const Vector3 e = e_dir(O, X_WO, c.f2.index);
      to = from.dot(e) >= 0 ? e : Vector3(-e);
      break;
    }
    default: return Pose::Identity();
  }
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(from, to);
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = c.pivot_W - X.linear() * c.pivot_W;
  return X;
}

}  // namespace teleprog::world
