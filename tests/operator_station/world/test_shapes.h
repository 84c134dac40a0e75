#pragma once
// Hand-built shapes and scenes shared by the world tests.

#include "common/geometry/pose.h"
#include "common/geometry/rpy.h"
#include "operator_station/world/polyhedron.h"
#include "operator_station/world/scene.h"

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

namespace teleprog::world::test {

using geometry::Pose;
using geometry::Vector3;

inline Pose make(const Vector3& p, const Vector3& rpy = Vector3::Zero()) {
  return geometry::make_pose_rpy(p, rpy);
}

/// Rotation by `angle` about the line through `point` along `axis` (world), applied to X.
inline Pose rotate_about(const Pose& X, const Vector3& point, const Vector3& axis, double angle) {
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  R.translation() = point - R.linear() * point;
  return R * X;
}

/// Builds meshes from polygons given in any orientation plus their intended outward normal.
struct MeshBuilder {
  std::vector<Vector3> vertices;
  std::vector<std::vector<int>> loops;
  std::map<std::tuple<long, long, long>, int> ids;
  int id(const Vector3& p) {
    const auto k = std::make_tuple(std::lround(p.x() * 1e6), std::lround(p.y() * 1e6), std::lround(p.z() * 1e6));
    auto it = ids.find(k);
    if (it != ids.end()) return it->second;
    vertices.push_back(p);
    ids[k] = static_cast<int>(vertices.size()) - 1;
    return ids[k];
  }
  void face(const std::vector<Vector3>& polygon, const Vector3& outward) {
    std::vector<int> loop;
    Vector3 n = Vector3::Zero();
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      n += polygon[i].cross(polygon[(i + 1) % polygon.size()]);
      loop.push_back(id(polygon[i]));
    }
    if (n.dot(outward) < 0) std::reverse(loop.begin(), loop.end());
    loops.push_back(loop);
  }
  Polyhedron build() const { return Polyhedron::from_mesh(vertices, loops); }
};

/// Prism: polygon (x, z) extruded along y in [-half_y, half_y].
inline Polyhedron extrude_xz(const std::vector<std::pair<double, double>>& xz, double half_y) {
  MeshBuilder m;
  std::vector<Vector3> front, back;
  for (const auto& p : xz) {
    front.emplace_back(p.first, -half_y, p.second);
    back.emplace_back(p.first, half_y, p.second);
  }
  m.face(front, -Vector3::UnitY());
  m.face(back, Vector3::UnitY());
  for (std::size_t i = 0; i < xz.size(); ++i) {
    const std::size_t j = (i + 1) % xz.size();
    // Outward for a counter-clockwise (x, z) polygon seen from -y: (dz, -dx) in (x, z).
    const double dx = xz[j].first - xz[i].first, dz = xz[j].second - xz[i].second;
    m.face({front[i], front[j], back[j], back[i]}, Vector3(dz, 0, -dx));
  }
  return m.build();
}

inline std::vector<Vector3> extrude_points(const std::vector<std::pair<double, double>>& xz, double half_y) {
  std::vector<Vector3> pts;
  for (const auto& p : xz) {
    pts.emplace_back(p.first, -half_y, p.second);
    pts.emplace_back(p.first, half_y, p.second);
  }
  return pts;
}

/// V-groove block: x in [-1, 1], z in [0, 1], groove from (+-0.2, 1) down to (0, 0.5), scaled.
inline std::vector<std::pair<double, double>> groove_polygon(double s) {
  // Counter-clockwise in (x, z) seen from -y.
  return {{-s, 0}, {s, 0}, {s, s}, {0.2 * s, s}, {0, 0.5 * s}, {-0.2 * s, s}, {-s, s}};
}

inline Object groove_object(const std::string& name, double s, const Pose& X_WO) {
  Object o;
  o.name = name;
  o.X_WO = X_WO;
  o.shape = extrude_xz(groove_polygon(s), 0.5 * s);
  o.pieces.push_back(Polyhedron::convex_hull(
      extrude_points({{-s, 0}, {0, 0}, {0, 0.5 * s}, {-0.2 * s, s}, {-s, s}}, 0.5 * s)));
  o.pieces.push_back(Polyhedron::convex_hull(
      extrude_points({{0, 0}, {s, 0}, {s, s}, {0.2 * s, s}, {0, 0.5 * s}}, 0.5 * s)));
  return o;
}

/// Cube [0, 2s]^3 without the corner cube [s, 2s]^3: (s, s, s) is a concave vertex.
inline Polyhedron notched_cube(double s) {
  MeshBuilder m;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    auto P = [&](double va, double vb, double vc) {
      Vector3 p;
      p[a] = va, p[b] = vb, p[c] = vc;
      return p;
    };
    Vector3 na = Vector3::Zero();
    na[a] = 1;
    m.face({P(0, 0, 0), P(0, 2 * s, 0), P(0, 2 * s, 2 * s), P(0, 0, 2 * s)}, -na);
    m.face({P(2 * s, 0, 0), P(2 * s, 2 * s, 0), P(2 * s, 2 * s, s), P(2 * s, s, s), P(2 * s, s, 2 * s),
            P(2 * s, 0, 2 * s)},
           na);
    m.face({P(s, s, s), P(s, 2 * s, s), P(s, 2 * s, 2 * s), P(s, s, 2 * s)}, na);
  }
  return m.build();
}

inline Object notched_object(const std::string& name, double s, const Pose& X_WO) {
  Object o;
  o.name = name;
  o.X_WO = X_WO;
  o.shape = notched_cube(s);
  auto box = [&](const Vector3& lo, const Vector3& hi) {
    std::vector<Vector3> pts;
    for (int i = 0; i < 8; ++i) {
      pts.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    }
    return Polyhedron::convex_hull(pts);
  };
  o.pieces.push_back(box({0, 0, 0}, {2 * s, 2 * s, s}));      // bottom slab
  o.pieces.push_back(box({0, 0, s}, {s, 2 * s, 2 * s}));      // back column
  o.pieces.push_back(box({s, 0, s}, {2 * s, s, 2 * s}));      // side column
  return o;
}

/// Narrow pyramid with its apex at the origin pointing along -axis, height h, base half-width w.
inline Polyhedron pyramid(const Vector3& axis, double h, double w) {
  const Vector3 d = axis.normalized();
  const Vector3 a = d.unitOrthogonal(), b = d.cross(a);
  std::vector<Vector3> pts = {Vector3::Zero()};
  for (int i = 0; i < 4; ++i) {
    const double sa = (i & 1) ? w : -w, sb = (i & 2) ? w : -w;
    pts.push_back(d * h + a * sa + b * sb);
  }
  return Polyhedron::convex_hull(pts);
}

/// Wedge (triangular prism) with its sharp edge along y at the origin, pointing down (-z).
inline Polyhedron wedge(double h, double w, double half_y) {
  return Polyhedron::convex_hull(extrude_points({{0, 0}, {w, h}, {-w, h}}, half_y));
}

inline Object object(const std::string& name, const Polyhedron& shape, const Pose& X_WO,
                     bool fixed = true) {
  Object o;
  o.name = name;
  o.X_WO = X_WO;
  o.shape = shape;
  o.pieces = {shape};
  o.fixed = fixed;
  o.movable = !fixed;
  return o;
}

/// Random convex polytope: hull of n points on a randomly scaled ellipsoid.
inline Polyhedron random_convex(std::mt19937& rng, int n, double size) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  const Vector3 axes(u(rng) * size, u(rng) * size, u(rng) * size);
  std::vector<Vector3> pts;
  for (int i = 0; i < n; ++i) {
    Vector3 p(g(rng), g(rng), g(rng));
    pts.push_back(p.normalized().cwiseProduct(axes));
  }
  return Polyhedron::convex_hull(pts);
}

// A regular n-gon prism: radius r about the axis through c along `axis` (0 x, 1 y, 2 z), one vertex
// at angle 0 of the other two coordinates, spanning [lo, hi] along the axis (PUMA link shapes).
inline Polyhedron prism(int n, double r, const Vector3& c, int axis, double lo, double hi) {
  std::vector<Vector3> pts;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  for (int k = 0; k < n; ++k) {
    for (const double h : {lo, hi}) {
      Vector3 p = c;
      p[u] += r * std::cos(2 * M_PI * k / n);
      p[v] += r * std::sin(2 * M_PI * k / n);
      p[axis] = h;
      pts.push_back(p);
    }
  }
  return Polyhedron::convex_hull(pts);
}

struct PrismPair {
  Polyhedron A, B;
  Pose X_WA, X_WB;
};

// Two 12-sided PUMA link prisms (an upright one and one across it) about 1 cm apart, at a pose
// taken from the real-PUMA benchmark: FCL's libccd answer misses the engine's 1e-10 m
// certificate there by ~1e-9 m.
inline PrismPair link_prisms_about_1cm_apart() {
  PrismPair p{prism(12, 0.08505, Vector3::Zero(), 2, 0.0, 0.42183),
              prism(12, 0.08, Vector3(-0.0203, 0, 0), 1, -0.055, 0.055), make({-0.5, 0.15, 0.11131945608164211}),
              Pose::Identity()};
  p.X_WB.linear() << -0.13962329351577685, 1.9996101304723117e-05, 0.990204693741634,  //
      2.8120371352571525e-06, 0.9999999998000777, -1.9797396980959119e-05,             //
      -0.99020469393954091, 2.031460081422065e-08, -0.13962329354409286;
  p.X_WB.linear() = geometry::orthonormalize(p.X_WB.linear());
  p.X_WB.translation() << -0.42757036766120354, -5.1451483471240662e-05, 0.33785879423175247;
  return p;
}

inline Pose random_pose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Vector3(u(rng), u(rng), u(rng)) * extent;
  return X;
}

}  // namespace teleprog::world::test
