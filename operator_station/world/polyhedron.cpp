#include "operator_station/world/polyhedron.h"

#include "common/geometry/mesh_check.h"
#include "common/geometry/mesh_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace teleprog::world {
namespace {

using geometry::half_edge_key;

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

// Merges groups of coplanar neighbouring faces whose union has a single boundary loop.
std::vector<std::vector<int>> merge_coplanar(const std::vector<Vector3>& v,
                                             const std::vector<std::vector<int>>& loops,
                                             const std::vector<Vector3>& normals, double tol) {
  const std::size_t nf = loops.size();
  std::unordered_map<std::uint64_t, int> half;  // directed edge -> face
  for (std::size_t f = 0; f < nf; ++f) {
    for (std::size_t i = 0; i < loops[f].size(); ++i) {
      half[half_edge_key(loops[f][i], loops[f][(i + 1) % loops[f].size()])] = static_cast<int>(f);
    }
  }
  UnionFind groups(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    for (std::size_t i = 0; i < loops[f].size(); ++i) {
      const int a = loops[f][i], b = loops[f][(i + 1) % loops[f].size()];
      const int g = half.at(half_edge_key(b, a));
      if (g <= static_cast<int>(f)) continue;
      if (normals[f].dot(normals[g]) < 1.0 - 1e-12) continue;
      bool coplanar = true;
      for (int w : loops[g]) {
        coplanar = coplanar && std::abs(normals[f].dot(v[w] - v[a])) <= tol;
      }
      if (coplanar) groups.unite(static_cast<int>(f), g);
    }
  }
  std::unordered_map<int, std::vector<int>> members;
  for (std::size_t f = 0; f < nf; ++f) members[groups.find(static_cast<int>(f))].push_back(static_cast<int>(f));
  std::vector<std::vector<int>> result;
  std::vector<int> order;  // deterministic order: by smallest member
  for (auto& entry : members) order.push_back(entry.first);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return members[a].front() < members[b].front(); });
  for (int root : order) {
    const auto& group = members[root];
    if (group.size() == 1) {
      result.push_back(loops[group[0]]);
      continue;
    }
    std::unordered_map<int, int> next;  // boundary half-edge a -> b
    bool pinched = false;
    for (int f : group) {
      for (std::size_t i = 0; i < loops[f].size(); ++i) {
        const int a = loops[f][i], b = loops[f][(i + 1) % loops[f].size()];
        if (groups.find(half.at(half_edge_key(b, a))) == root) continue;  // interior edge
        pinched = pinched || next.count(a) > 0;
        next[a] = b;
      }
    }
    std::vector<int> loop;
    if (!pinched && !next.empty()) {
      const int start = next.begin()->first;
      int cur = start;
      do {
        loop.push_back(cur);
        auto it = next.find(cur);
        if (it == next.end()) break;
        cur = it->second;
      } while (cur != start && loop.size() <= next.size());
      if (cur != start || loop.size() != next.size()) loop.clear();
    }
    if (loop.empty()) {
      for (int f : group) result.push_back(loops[f]);
    } else {
      result.push_back(loop);
    }
  }
  return result;
}

// The hull's starting tetrahedron from extreme points: the lowest x, the farthest from it, the
// farthest from their line, the farthest from their plane. @throws PolyhedronError when the
// points are collinear or coplanar (within tol).
std::array<int, 4> initial_tetrahedron(const std::vector<Vector3>& points, double tol) {
  const std::size_t n = points.size();
  int i0 = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (points[i].x() < points[i0].x()) i0 = static_cast<int>(i);
  }
  int i1 = -1;
  double best = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (points[i] - points[i0]).squaredNorm();
    if (d > best) best = d, i1 = static_cast<int>(i);
  }
  const Vector3 axis = (points[i1] - points[i0]).normalized();
  int i2 = -1;
  best = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3 r = points[i] - points[i0];
    const double d = (r - axis * axis.dot(r)).norm();
    if (d > best) best = d, i2 = static_cast<int>(i);
  }
  if (best <= tol) throw PolyhedronError("the vertices are collinear: no volume");
  const Vector3 pn = (points[i1] - points[i0]).cross(points[i2] - points[i0]).normalized();
  int i3 = -1;
  best = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::abs(pn.dot(points[i] - points[i0]));
    if (d > best) best = d, i3 = static_cast<int>(i);
  }
  if (best <= tol) throw PolyhedronError("the vertices are coplanar: no volume");
  return {i0, i1, i2, i3};
}

// The incremental convex hull's triangles (outward normals, dead once a point sees them) with
// the half-edge map of the live ones.
struct HullTriangles {
  struct Tri {
    int a, b, c;
    Vector3 n;
    double off;
    bool alive;
  };
  const std::vector<Vector3>& points;
  double tol;
  std::vector<Tri> tris;
  std::unordered_map<std::uint64_t, int> half;
  std::vector<int> visible;
  std::vector<std::pair<int, int>> horizon;

  HullTriangles(const std::vector<Vector3>& p, double tolerance) : points(p), tol(tolerance) {}

  void add(int a, int b, int c) {
    Vector3 nn = (points[b] - points[a]).cross(points[c] - points[a]);
    nn.normalize();
    tris.push_back({a, b, c, nn, nn.dot(points[a]), true});
    const int id = static_cast<int>(tris.size()) - 1;
    half[half_edge_key(a, b)] = id;
    half[half_edge_key(b, c)] = id;
    half[half_edge_key(c, a)] = id;
  }
  // The tetrahedron's four faces, each oriented away from its centroid.
  void start(const std::array<int, 4>& t) {
    const Vector3 centroid = (points[t[0]] + points[t[1]] + points[t[2]] + points[t[3]]) / 4.0;
    const int quad[4][3] = {{t[0], t[1], t[2]}, {t[0], t[3], t[1]}, {t[0], t[2], t[3]}, {t[1], t[3], t[2]}};
    for (const auto& q : quad) {
      const Vector3 nn = (points[q[1]] - points[q[0]]).cross(points[q[2]] - points[q[0]]);
      if (nn.dot(points[q[0]] - centroid) > 0) {
        add(q[0], q[1], q[2]);
      } else {
        add(q[0], q[2], q[1]);
      }
    }
  }
  // Adds point pi when it lies outside (by more than tol): the triangles it sees die, their
  // horizon is joined to it.
  void insert(int pi) {
    const Vector3& p = points[static_cast<std::size_t>(pi)];
    visible.clear();
    for (std::size_t t = 0; t < tris.size(); ++t) {
      if (tris[t].alive && tris[t].n.dot(p) - tris[t].off > tol) visible.push_back(static_cast<int>(t));
    }
    if (visible.empty()) return;
    for (int t : visible) tris[t].alive = false;
    horizon.clear();
    for (int t : visible) {
      const int e[3][2] = {{tris[t].a, tris[t].b}, {tris[t].b, tris[t].c}, {tris[t].c, tris[t].a}};
      for (const auto& ab : e) {
        const auto it = half.find(half_edge_key(ab[1], ab[0]));
        if (it != half.end() && tris[it->second].alive) horizon.emplace_back(ab[0], ab[1]);
      }
    }
    for (int t : visible) {
      half.erase(half_edge_key(tris[t].a, tris[t].b));
      half.erase(half_edge_key(tris[t].b, tris[t].c));
      half.erase(half_edge_key(tris[t].c, tris[t].a));
    }
    for (const auto& ab : horizon) add(ab.first, ab.second, pi);
  }
  // How far p lies outside the hull (negative inside).
  double outside(const Vector3& p) const {
    double out = -std::numeric_limits<double>::infinity();
    for (const auto& t : tris) {
      if (t.alive) out = std::max(out, t.n.dot(p) - t.off);
    }
    return out;
  }
};

// Drops vertices that lie on a straight edge (exactly two neighbours, collinear within 10 tol).
void drop_straight_edge_vertices(const std::vector<Vector3>& vertices, std::vector<std::vector<int>>& loops,
                                 double tol) {
  const int nv = static_cast<int>(vertices.size());
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::vector<int>> nbrs(nv);
    for (const auto& loop : loops) {
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const int a = loop[i], b = loop[(i + 1) % loop.size()];
        if (std::find(nbrs[a].begin(), nbrs[a].end(), b) == nbrs[a].end()) nbrs[a].push_back(b);
        if (std::find(nbrs[b].begin(), nbrs[b].end(), a) == nbrs[b].end()) nbrs[b].push_back(a);
      }
    }
    for (int vtx = 0; vtx < nv && !changed; ++vtx) {
      if (nbrs[vtx].size() != 2) continue;
      const Vector3 d = (vertices[nbrs[vtx][1]] - vertices[nbrs[vtx][0]]).normalized();
      const Vector3 r = vertices[vtx] - vertices[nbrs[vtx][0]];
      if ((r - d * d.dot(r)).norm() > 10 * tol) continue;
      for (auto& loop : loops) loop.erase(std::remove(loop.begin(), loop.end(), vtx), loop.end());
      changed = true;
    }
  }
}

}  // namespace

const char* to_string(Convexity c) {
  switch (c) {
    case Convexity::convex: return "convex";
    case Convexity::concave: return "concave";
    case Convexity::saddle: return "saddle";
  }
  return "?";
}

// ------------------------------------------------------------------------------------------------
// Builders

Polyhedron Polyhedron::box(const Vector3& size_m) {
  if (!size_m.allFinite() || size_m.minCoeff() <= 0.0) {
    throw PolyhedronError("box size " + geometry::to_string(size_m) + " must be positive and finite");
  }
  const Vector3 h = size_m / 2.0;
  std::vector<Vector3> v;
  for (int i = 0; i < 8; ++i) {
    v.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  // Counter-clockwise seen from outside.
  const std::vector<std::vector<int>> loops = {
      {0, 2, 3, 1},  // -z
      {4, 5, 7, 6},  // +z
      {0, 1, 5, 4},  // -y
      {2, 6, 7, 3},  // +y
      {0, 4, 6, 2},  // -x
      {1, 3, 7, 5},  // +x
  };
  return from_mesh(v, loops);
}

Polyhedron Polyhedron::convex_hull(const std::vector<Vector3>& points, bool require_all_vertices,
                                   const BuildOptions& options) {
  const std::size_t n = points.size();
  if (n < 4) {
    throw PolyhedronError("a convex polyhedron needs at least 4 vertices, got " +
                          std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!points[i].allFinite()) {
      throw PolyhedronError("vertex " + std::to_string(i) + " is not finite");
    }
  }
  const double diag = geometry::bounding_box_diagonal(points);
  const double tol = std::max(options.relative_tolerance * diag, 1e-15);
  if (diag <= 0.0) throw PolyhedronError("all vertices coincide");

  const std::array<int, 4> tetra = initial_tetrahedron(points, tol);
  HullTriangles hull(points, tol);
  hull.start(tetra);
  std::vector<char> used(n, 0);
  for (int i : tetra) used[static_cast<std::size_t>(i)] = 1;
  for (std::size_t pi = 0; pi < n; ++pi) {
    if (!used[pi]) hull.insert(static_cast<int>(pi));
  }
  // Hull vertices and faces, compactly re-indexed.
  std::vector<int> remap(n, -1);
  std::vector<Vector3> hv;
  std::vector<std::vector<int>> loops;
  for (const auto& t : hull.tris) {
    if (!t.alive) continue;
    std::vector<int> loop;
    for (int idx : {t.a, t.b, t.c}) {
      if (remap[idx] < 0) {
        remap[idx] = static_cast<int>(hv.size());
        hv.push_back(points[idx]);
      }
      loop.push_back(remap[idx]);
    }
    loops.push_back(loop);
  }
  if (require_all_vertices) {
    for (std::size_t i = 0; i < n; ++i) {
      if (remap[i] >= 0) continue;
      const double outside = hull.outside(points[i]);
      if (outside < -tol) {
        throw PolyhedronError("vertex " + std::to_string(i) + " " + geometry::to_string(points[i]) +
                              " lies inside the hull of the others (by " +
                              std::to_string(-outside) +
                              " m): the shape declared convex is not convex");
      }
    }
  }
  Polyhedron result = from_mesh(hv, loops, options);
  if (!result.is_convex()) {
    throw PolyhedronError("internal error: convex hull is not convex");
  }
  return result;
}

Polyhedron Polyhedron::from_mesh(const std::vector<Vector3>& vertices,
                                 const std::vector<std::vector<int>>& loops_in,
                                 const BuildOptions& options) {
  const int nv = static_cast<int>(vertices.size());
  geometry::ClosedMesh checked;
  try {
    checked = geometry::check_closed_mesh(vertices, loops_in, options.relative_tolerance);
  } catch (const geometry::MeshError& e) {
    throw PolyhedronError(e.what());
  }
  const double tol = checked.tolerance_m;
  const std::vector<Vector3>& normals = checked.normals;
  const double volume = checked.volume_m3;

  std::vector<std::vector<int>> loops =
      options.merge_coplanar ? merge_coplanar(vertices, loops_in, normals, 10 * tol) : loops_in;
  drop_straight_edge_vertices(vertices, loops, tol);

  Polyhedron P;
  std::vector<int> remap(nv, -1);
  for (auto& loop : loops) {
    for (int& idx : loop) {
      if (remap[idx] < 0) {
        remap[idx] = static_cast<int>(P.vertices_.size());
        P.vertices_.push_back(vertices[idx]);
      }
      idx = remap[idx];
    }
    Face face;
    face.loop = loop;
    P.faces_.push_back(face);
  }
  P.volume_m3_ = volume;
  P.finish(tol);
  return P;
}

void Polyhedron::finish(double tolerance_m) {
  tolerance_m_ = tolerance_m;
  const int nv = static_cast<int>(vertices_.size());
  std::unordered_map<std::uint64_t, int> edge_of;  // undirected (min,max) -> edge
  edges_.clear();  // rebuilt from the faces (transformed() calls finish on a finished copy)
  vertex_edges_.assign(nv, {});
  vertex_faces_.assign(nv, {});
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    Face& face = faces_[f];
    const auto& loop = face.loop;
    const Vector3 nn = geometry::newell_normal(vertices_, loop);
    face.area_m2 = nn.norm() / 2.0;
    face.normal_O = nn.normalized();
    // Area centroid by a triangle fan.
    Vector3 c = Vector3::Zero();
    double total = 0;
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
      const Vector3& a = vertices_[loop[0]];
      const Vector3& b = vertices_[loop[i]];
      const Vector3& d = vertices_[loop[i + 1]];
      const double w = (b - a).cross(d - a).dot(face.normal_O);
      c += w * (a + b + d) / 3.0;
      total += w;
    }
    face.centroid_O = total != 0 ? Vector3(c / total) : vertices_[loop[0]];
    face.offset_m = face.normal_O.dot(face.centroid_O);
    face.u_O = face.normal_O.unitOrthogonal();
    face.v_O = face.normal_O.cross(face.u_O).normalized();
    face.loop_2d.clear();
    for (const int i : loop) {
      const Vector3 d = vertices_[i] - face.centroid_O;
      face.loop_2d.emplace_back(face.u_O.dot(d), face.v_O.dot(d));
    }
    face.convex_polygon = true;
    face.edges.clear();
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()], d = loop[(i + 2) % loop.size()];
      const double turn =
          (vertices_[b] - vertices_[a]).cross(vertices_[d] - vertices_[b]).dot(face.normal_O);
      if (turn < -tolerance_m * tolerance_m) face.convex_polygon = false;
      const std::uint64_t k = half_edge_key(std::min(a, b), std::max(a, b));
      auto it = edge_of.find(k);
      int e;
      if (it == edge_of.end()) {
        e = static_cast<int>(edges_.size());
        edges_.push_back({a, b, static_cast<int>(f), -1, Convexity::convex});
        edge_of.emplace(k, e);
        vertex_edges_[a].push_back(e);
        vertex_edges_[b].push_back(e);
      } else {
        e = it->second;
        edges_[e].face_right = static_cast<int>(f);
      }
      face.edges.push_back(e);
      vertex_faces_[a].push_back(static_cast<int>(f));
    }
  }
  convex_ = true;
  for (auto& e : edges_) {
    const Vector3& nl = faces_[e.face_left].normal_O;
    const Vector3& nr = faces_[e.face_right].normal_O;
    const double s = nl.cross(nr).dot(vertices_[e.v1] - vertices_[e.v0]);
    e.convexity = s >= -1e-12 * (vertices_[e.v1] - vertices_[e.v0]).norm() ? Convexity::convex
                                                                              : Convexity::concave;
    if (e.convexity == Convexity::concave) convex_ = false;
  }
  neighbour_begin_.assign(1, 0);
  neighbours_.clear();
  for (int v = 0; v < nv; ++v) {
    for (int e : vertex_edges_[v]) neighbours_.push_back(edges_[e].v0 == v ? edges_[e].v1 : edges_[e].v0);
    neighbour_begin_.push_back(static_cast<int>(neighbours_.size()));
  }
  vertex_convexity_.assign(nv, Convexity::convex);
  for (int v = 0; v < nv; ++v) {
    bool any_convex = false, any_concave = false;
    for (int e : vertex_edges_[v]) {
      (edges_[e].convexity == Convexity::convex ? any_convex : any_concave) = true;
    }
    vertex_convexity_[v] = any_concave ? (any_convex ? Convexity::saddle : Convexity::concave)
                                       : Convexity::convex;
  }
  if (convex_) {
    // Locally convex everywhere; also require every vertex behind every face plane.
    for (const auto& face : faces_) {
      for (const auto& p : vertices_) {
        if (face.normal_O.dot(p) - face.offset_m > 100 * tolerance_m) convex_ = false;
      }
    }
  }
  Vector3 lo = vertices_[0], hi = vertices_[0];
  for (const auto& p : vertices_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  sphere_center_O_ = (lo + hi) / 2.0;
  sphere_radius_m_ = 0;
  for (const auto& p : vertices_) {
    sphere_radius_m_ = std::max(sphere_radius_m_, (p - sphere_center_O_).norm());
  }
  volume_m3_ = 0;
  for (const auto& face : faces_) {
    const auto& loop = face.loop;
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
      volume_m3_ +=
          vertices_[loop[0]].dot(vertices_[loop[i]].cross(vertices_[loop[i + 1]])) / 6.0;
    }
  }
}

Polyhedron Polyhedron::transformed(const Pose& X_AO) const {
  Polyhedron P = *this;
  for (auto& v : P.vertices_) v = X_AO * v;
  P.finish(tolerance_m_);
  return P;
}

namespace {
Polyhedron from_mesh_file(const std::string& path, const geometry::MeshData& mesh,
                          const BuildOptions& options) {
  try {
    return Polyhedron::from_mesh(mesh.vertices_m, mesh.faces, options);
  } catch (const PolyhedronError& e) {
    throw PolyhedronError(geometry::mesh_file_error(path, e.what()));
  }
}
}  // namespace

Polyhedron Polyhedron::load_obj(const std::string& path, double scale, const BuildOptions& options) {
  geometry::MeshData mesh;
  try {
    mesh = geometry::read_obj_file(path, scale);
  } catch (const geometry::MeshFileError& e) {
    throw PolyhedronError(e.what());
  }
  return from_mesh_file(path, mesh, options);
}

Polyhedron Polyhedron::load_mesh_file(const std::string& path, double scale,
                                      const BuildOptions& options) {
  geometry::MeshData mesh;
  try {
    mesh = geometry::read_mesh_file(path, scale, options.relative_tolerance);
  } catch (const geometry::MeshFileError& e) {
    throw PolyhedronError(e.what());
  }
  return from_mesh_file(path, mesh, options);
}

// ------------------------------------------------------------------------------------------------
// Feature geometry

Vector3 Polyhedron::edge_direction(int e) const {
  return (vertices_[edges_[e].v1] - vertices_[edges_[e].v0]).normalized();
}
Vector3 Polyhedron::edge_midpoint(int e) const {
  return (vertices_[edges_[e].v1] + vertices_[edges_[e].v0]) / 2.0;
}
Vector3 Polyhedron::edge_normal(int e) const {
  const Vector3 s = faces_[edges_[e].face_left].normal_O + faces_[edges_[e].face_right].normal_O;
  return s.normalized();
}
Vector3 Polyhedron::vertex_normal(int v) const {
  Vector3 s = Vector3::Zero();
  for (int f : vertex_faces_[v]) {
    const auto& loop = faces_[f].loop;
    const auto it = std::find(loop.begin(), loop.end(), v);
    const std::size_t i = static_cast<std::size_t>(it - loop.begin());
    const Vector3 a = (vertices_[loop[(i + 1) % loop.size()]] - vertices_[v]).normalized();
    const Vector3 b = (vertices_[loop[(i + loop.size() - 1) % loop.size()]] - vertices_[v]).normalized();
    const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    s += angle * faces_[f].normal_O;
  }
  return s.normalized();
}
int Polyhedron::support(const Vector3& dir) const {
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const double value = vertices_[i].dot(dir);
    if (value > best_value) best_value = value, best = static_cast<int>(i);
  }
  return best;
}

int Polyhedron::support_climb(const Vector3& dir, int start) const {
  int cur = (start >= 0 && start < static_cast<int>(vertices_.size())) ? start : 0;
  double value = vertices_[cur].dot(dir);
  const int* nb = neighbours_.data();
  for (bool moved = true; moved;) {
    moved = false;
    const int end = neighbour_begin_[cur + 1];
    for (int k = neighbour_begin_[cur]; k < end; ++k) {  // in vertex_edges_ order
      const int other = nb[k];
      const double candidate = vertices_[other].dot(dir);
      if (candidate > value) {
        value = candidate;
        cur = other;
        moved = true;
        break;
      }
    }
  }
  return cur;
}

// ------------------------------------------------------------------------------------------------
// Exact reference distance

double closest_points_segments(const Vector3& p1, const Vector3& q1, const Vector3& p2,
                               const Vector3& q2, Vector3& c1, Vector3& c2) {
  const Vector3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  const double tiny = 1e-300;
  if (a <= tiny && e <= tiny) {
    c1 = p1;
    c2 = p2;
    return (c1 - c2).squaredNorm();
  }
  if (a <= tiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + d1 * s;
  c2 = p2 + d2 * t;
  return (c1 - c2).squaredNorm();
}

namespace {

bool inside_polygon(const std::vector<Vector3>& v, const Face& face, const Vector3& n,
                    const Vector3& p, double tol) {
  for (std::size_t i = 0; i < face.loop.size(); ++i) {
    const Vector3& a = v[face.loop[i]];
    const Vector3& b = v[face.loop[(i + 1) % face.loop.size()]];
    if ((b - a).cross(p - a).dot(n) < -tol * (b - a).norm()) return false;
  }
  return true;
}

struct WorldShape {
  std::vector<Vector3> v;
  std::vector<Vector3> n;
  std::vector<double> off;
};

WorldShape to_world(const Polyhedron& P, const Pose& X) {
  WorldShape w;
  for (const auto& p : P.vertices()) w.v.push_back(X * p);
  for (const auto& f : P.faces()) {
    w.n.push_back(X.linear() * f.normal_O);
    w.off.push_back(w.n.back().dot(X * f.centroid_O));
  }
  return w;
}

bool point_inside(const WorldShape& S, const Vector3& p) {
  for (std::size_t f = 0; f < S.n.size(); ++f) {
    if (S.n[f].dot(p) - S.off[f] > 0) return false;
  }
  return true;
}

bool segment_hits_face(const WorldShape& S, const Polyhedron& P, std::size_t f, const Vector3& a,
                       const Vector3& b) {
  const double da = S.n[f].dot(a) - S.off[f], db = S.n[f].dot(b) - S.off[f];
  if ((da > 0 && db > 0) || (da < 0 && db < 0)) return false;
  if (da == db) return false;  // parallel in-plane: caught by edge/edge distance 0
  const Vector3 x = a + (b - a) * (da / (da - db));
  return inside_polygon(S.v, P.faces()[f], S.n[f], x, 0.0);
}

}  // namespace

ExactDistance exact_convex_distance(const Polyhedron& A, const Pose& X_WA, const Polyhedron& B,
                                    const Pose& X_WB) {
  const WorldShape a = to_world(A, X_WA), b = to_world(B, X_WB);
  ExactDistance best;
  best.distance_m = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vector3& pa, const Vector3& pb) {
    const double d = (pa - pb).norm();
    if (d < best.distance_m) best.distance_m = d, best.p_A_W = pa, best.p_B_W = pb;
  };
  for (std::size_t f = 0; f < B.faces().size(); ++f) {
    for (const auto& p : a.v) {
      const Vector3 q = p - b.n[f] * (b.n[f].dot(p) - b.off[f]);
      if (inside_polygon(b.v, B.faces()[f], b.n[f], q, 0.0)) consider(p, q);
    }
  }
  for (std::size_t f = 0; f < A.faces().size(); ++f) {
    for (const auto& p : b.v) {
      const Vector3 q = p - a.n[f] * (a.n[f].dot(p) - a.off[f]);
      if (inside_polygon(a.v, A.faces()[f], a.n[f], q, 0.0)) consider(q, p);
    }
  }
  for (const auto& ea : A.edges()) {
    for (const auto& eb : B.edges()) {
      Vector3 ca, cb;
      closest_points_segments(a.v[ea.v0], a.v[ea.v1], b.v[eb.v0], b.v[eb.v1], ca, cb);
      consider(ca, cb);
    }
  }
  bool overlap = point_inside(b, a.v[0]) || point_inside(a, b.v[0]);
  for (std::size_t f = 0; f < B.faces().size() && !overlap; ++f) {
    for (const auto& e : A.edges()) {
      if (segment_hits_face(b, B, f, a.v[e.v0], a.v[e.v1])) overlap = true;
    }
  }
  for (std::size_t f = 0; f < A.faces().size() && !overlap; ++f) {
    for (const auto& e : B.edges()) {
      if (segment_hits_face(a, A, f, b.v[e.v0], b.v[e.v1])) overlap = true;
    }
  }
  if (overlap) {
    best.overlapping = true;
    best.distance_m = 0.0;
  }
  return best;
}

}  // namespace teleprog::world
