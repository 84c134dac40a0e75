#include "common/geometry/convex_decomposition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

namespace teleprog::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Plane {  // n . x = d, n unit; the kept side is n . x <= d
  Vector3 n = Vector3::UnitZ();
  double d = 0.0;
  double signed_distance(const Vector3& x) const { return n.dot(x) - d; }
  Plane flipped() const { return {-n, -d}; }
};

// A convex polytope: corners, faces (counter-clockwise seen from outside) and their planes.
struct Cell {
  std::vector<Vector3> v;
  std::vector<std::vector<int>> faces;
  std::vector<Plane> planes;
};

Vector3 newell(const std::vector<Vector3>& p) {
  Vector3 n = Vector3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vector3& a = p[i];
    const Vector3& b = p[(i + 1) % p.size()];
    n += Vector3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                 (a.x() - b.x()) * (a.y() + b.y()));
  }
  return n;
}

std::vector<Vector3> loop_points(const std::vector<Vector3>& v, const std::vector<int>& loop) {
  std::vector<Vector3> p;
  p.reserve(loop.size());
  for (int i : loop) p.push_back(v[static_cast<std::size_t>(i)]);
  return p;
}

double volume_of(const std::vector<Vector3>& v, const std::vector<std::vector<int>>& faces) {
  double six_v = 0.0;
  for (const auto& f : faces) {
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      six_v += v[static_cast<std::size_t>(f[0])].dot(
          v[static_cast<std::size_t>(f[i])].cross(v[static_cast<std::size_t>(f[i + 1])]));
    }
  }
  return six_v / 6.0;
}

Cell box_cell(const Vector3& lo, const Vector3& hi) {
  Cell c;
  for (int k = 0; k < 8; ++k) {
    c.v.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  c.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  c.planes = {{-Vector3::UnitX(), -lo.x()}, {Vector3::UnitX(), hi.x()},
              {-Vector3::UnitY(), -lo.y()}, {Vector3::UnitY(), hi.y()},
              {-Vector3::UnitZ(), -lo.z()}, {Vector3::UnitZ(), hi.z()}};
  return c;
}

// The part of `cell` on the kept side of `plane` (points within tol of the plane count as on
// it); empty faces when nothing with volume remains.
Cell clip(const Cell& cell, const Plane& plane, double tol) {
  std::vector<double> s(cell.v.size());
  bool any_out = false, any_in = false;
  for (std::size_t i = 0; i < cell.v.size(); ++i) {
    s[i] = plane.signed_distance(cell.v[i]);
    any_out = any_out || s[i] > tol;
    any_in = any_in || s[i] < -tol;
  }
  if (!any_out) return cell;
  if (!any_in) return {};
  Cell out;
  std::vector<int> index(cell.v.size(), -1);
  std::unordered_map<std::uint64_t, int> crossing;
  std::vector<int> on_plane;
  auto keep = [&](int i) {
    if (index[static_cast<std::size_t>(i)] < 0) {
      index[static_cast<std::size_t>(i)] = static_cast<int>(out.v.size());
      out.v.push_back(cell.v[static_cast<std::size_t>(i)]);
      if (std::abs(s[static_cast<std::size_t>(i)]) <= tol) on_plane.push_back(index[static_cast<std::size_t>(i)]);
    }
    return index[static_cast<std::size_t>(i)];
  };
  auto cross_point = [&](int a, int b) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                              static_cast<std::uint32_t>(std::max(a, b));
    const auto it = crossing.find(key);
    if (it != crossing.end()) return it->second;
    const double sa = s[static_cast<std::size_t>(a)], sb = s[static_cast<std::size_t>(b)];
    const Vector3 p = cell.v[static_cast<std::size_t>(a)] +
                      (sa / (sa - sb)) * (cell.v[static_cast<std::size_t>(b)] - cell.v[static_cast<std::size_t>(a)]);
    const int id = static_cast<int>(out.v.size());
    out.v.push_back(p);
    on_plane.push_back(id);
    crossing.emplace(key, id);
    return id;
  };
  for (std::size_t f = 0; f < cell.faces.size(); ++f) {
    const auto& loop = cell.faces[f];
    std::vector<int> kept;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k], b = loop[(k + 1) % loop.size()];
      const double sa = s[static_cast<std::size_t>(a)], sb = s[static_cast<std::size_t>(b)];
      if (sa <= tol) kept.push_back(keep(a));
      if ((sa < -tol && sb > tol) || (sa > tol && sb < -tol)) kept.push_back(cross_point(a, b));
    }
    if (kept.size() >= 3) {
      out.faces.push_back(std::move(kept));
      out.planes.push_back(cell.planes[f]);
    }
  }
  // The cap: the points on the plane, ordered counter-clockwise about the plane's normal.
  std::sort(on_plane.begin(), on_plane.end());
  on_plane.erase(std::unique(on_plane.begin(), on_plane.end()), on_plane.end());
  if (on_plane.size() >= 3) {
    Vector3 c = Vector3::Zero();
    for (int i : on_plane) c += out.v[static_cast<std::size_t>(i)];
    c /= static_cast<double>(on_plane.size());
    const Vector3 u = plane.n.unitOrthogonal();
    const Vector3 w = plane.n.cross(u);
    auto angle = [&](int i) {
      const Vector3 r = out.v[static_cast<std::size_t>(i)] - c;
      return std::atan2(r.dot(w), r.dot(u));
    };
    std::sort(on_plane.begin(), on_plane.end(), [&](int a, int b) { return angle(a) < angle(b); });
    out.faces.push_back(on_plane);
    out.planes.push_back(plane);
  }
  if (out.faces.size() < 4) return {};
  return out;
}

double cell_volume(const Cell& c) { return c.faces.empty() ? 0.0 : volume_of(c.v, c.faces); }

Vector3 centroid_of(const Cell& c) {
  Vector3 m = Vector3::Zero();
  for (const auto& p : c.v) m += p;
  return m / static_cast<double>(c.v.size());
}

// True when the polygon has area inside the cell's interior (shrunk by tol).
bool crosses(const std::vector<Vector3>& polygon, const Cell& cell, double tol, double min_area) {
  std::vector<Vector3> p = polygon, q;
  for (const Plane& pl : cell.planes) {
    q.clear();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vector3& a = p[k];
      const Vector3& b = p[(k + 1) % p.size()];
      const double sa = pl.signed_distance(a) + tol, sb = pl.signed_distance(b) + tol;
      if (sa <= 0) q.push_back(a);
      if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) q.push_back(a + (sa / (sa - sb)) * (b - a));
    }
    p.swap(q);
    if (p.size() < 3) return false;
  }
  return 0.5 * newell(p).norm() > min_area;
}

// Winding number of the closed mesh about x (1 inside, 0 outside), from the faces' solid angles.
double winding_number(const std::vector<Vector3>& v, const std::vector<std::vector<int>>& faces,
                      const Vector3& x) {
  double omega = 0.0;
  for (const auto& f : faces) {
    const Vector3 a = v[static_cast<std::size_t>(f[0])] - x;
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const Vector3 b = v[static_cast<std::size_t>(f[i])] - x;
      const Vector3 c = v[static_cast<std::size_t>(f[i + 1])] - x;
      const double la = a.norm(), lb = b.norm(), lc = c.norm();
      omega += 2.0 * std::atan2(a.dot(b.cross(c)),
                                la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
    }
  }
  return omega / (4.0 * kPi);
}

struct BoundingBox {
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 hi = -Vector3::Constant(std::numeric_limits<double>::infinity());
  void add(const Vector3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// The union of a and b when it is convex: the intersection of the face half-spaces that
// contain both has then exactly their combined volume. Empty otherwise.
Cell convex_union(const Cell& a, const Cell& b, double tol, double vol_tol) {
  BoundingBox box;
  for (const auto& p : a.v) box.add(p);
  for (const auto& p : b.v) box.add(p);
  Cell c = box_cell(box.lo, box.hi);
  auto contains_all = [&](const Plane& pl, const Cell& other) {
    return std::all_of(other.v.begin(), other.v.end(),
                       [&](const Vector3& p) { return pl.signed_distance(p) <= tol; });
  };
  for (const auto* pair : {&a, &b}) {
    const Cell& other = pair == &a ? b : a;
    for (const Plane& pl : pair->planes) {
      if (contains_all(pl, other)) c = clip(c, pl, tol);
      if (c.faces.empty()) return {};
    }
  }
  if (std::abs(cell_volume(c) - cell_volume(a) - cell_volume(b)) > vol_tol) return {};
  return c;
}

}  // namespace

bool ConvexPiece::contains(const Vector3& x, double tol_m) const {
  for (std::size_t i = 0; i < plane_normals.size(); ++i) {
    if (plane_normals[i].dot(x) - plane_offsets[i] > tol_m) return false;
  }
  return true;
}

double mesh_volume(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& faces) {
  return volume_of(vertices, faces);
}

std::vector<ConvexPiece> convex_decomposition(const std::vector<Vector3>& vertices,
                                              const std::vector<std::vector<int>>& faces,
                                              const ConvexDecompositionOptions& options) {
  if (vertices.size() < 4 || faces.size() < 4) {
    throw ConvexDecompositionError("convex decomposition: a closed mesh needs at least 4 vertices and 4 faces");
  }
  // Closed and consistently oriented: every directed edge has exactly one opposite.
  std::unordered_map<std::uint64_t, int> directed;
  auto edge_key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  };
  for (const auto& f : faces) {
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int a = f[k], b = f[(k + 1) % f.size()];
      if (a < 0 || b < 0 || a >= static_cast<int>(vertices.size()) || b >= static_cast<int>(vertices.size())) {
        throw ConvexDecompositionError("convex decomposition: vertex index out of range");
      }
      ++directed[edge_key(a, b)];
    }
  }
  for (const auto& [key, count] : directed) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    const auto twin = directed.find(edge_key(b, a));
    if (count != 1 || twin == directed.end() || twin->second != 1) {
      throw ConvexDecompositionError("convex decomposition: the mesh is not closed and consistently oriented (edge " +
                                     std::to_string(a) + "-" + std::to_string(b) + ")");
    }
  }
  BoundingBox box;
  for (const auto& p : vertices) box.add(p);
  const double diag = (box.hi - box.lo).norm();
  const double tol = options.relative_tolerance * diag;
  const double min_area = tol * diag;
  const double mesh_vol = volume_of(vertices, faces);
  const double vol_tol = 1e-9 * std::abs(mesh_vol) + tol * diag * diag;

  std::vector<std::vector<Vector3>> polygons;
  std::vector<Plane> face_planes;
  std::vector<double> areas;
  for (const auto& f : faces) {
    polygons.push_back(loop_points(vertices, f));
    const Vector3 n = newell(polygons.back());
    const double area2 = n.norm();
    if (!(area2 > 0)) throw ConvexDecompositionError("convex decomposition: a face has no area");
    Vector3 c = Vector3::Zero();
    for (const auto& p : polygons.back()) c += p;
    c /= static_cast<double>(polygons.back().size());
    face_planes.push_back({n / area2, (n / area2).dot(c)});
    areas.push_back(0.5 * area2);
  }

  // Start cell: the box cut by the face planes that have the whole mesh behind them.
  Cell start = box_cell(box.lo, box.hi);
  for (const Plane& pl : face_planes) {
    const bool supporting = std::all_of(vertices.begin(), vertices.end(),
                                        [&](const Vector3& p) { return pl.signed_distance(p) <= tol; });
    if (supporting) start = clip(start, pl, tol);
  }
  if (start.faces.empty()) throw ConvexDecompositionError("convex decomposition: the mesh has no volume");

  struct Item {
    Cell cell;
    std::vector<int> crossing;  // faces with area inside the cell
  };
  std::vector<Item> stack;
  {
    Item first{start, {}};
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (crosses(polygons[f], start, tol, min_area)) first.crossing.push_back(static_cast<int>(f));
    }
    stack.push_back(std::move(first));
  }
  std::vector<Cell> pieces;
  int leaves = 0;
  while (!stack.empty()) {
    Item item = std::move(stack.back());
    stack.pop_back();
    if (item.crossing.empty()) {
      if (++leaves > options.max_cells) {
        throw ConvexDecompositionError("convex decomposition: needs more than " +
                                       std::to_string(options.max_cells) +
                                       " cells (a finely tessellated concave surface?)");
      }
      if (winding_number(vertices, faces, centroid_of(item.cell)) > 0.5) pieces.push_back(std::move(item.cell));
      continue;
    }
    // Split by the largest face crossing the cell: big faces first keeps the partition coarse.
    const int split = *std::max_element(item.crossing.begin(), item.crossing.end(),
                                        [&](int a, int b) { return areas[static_cast<std::size_t>(a)] < areas[static_cast<std::size_t>(b)]; });
    const Plane& pl = face_planes[static_cast<std::size_t>(split)];
    for (const Plane& side : {pl, pl.flipped()}) {
      Item child{clip(item.cell, side, tol), {}};
      if (child.cell.faces.empty() || cell_volume(child.cell) <= vol_tol) continue;
      for (int f : item.crossing) {
        if (f != split && crosses(polygons[static_cast<std::size_t>(f)], child.cell, tol, min_area)) {
          child.crossing.push_back(f);
        }
      }
      stack.push_back(std::move(child));
    }
  }

  // Merge while the union of two pieces is convex.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < pieces.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < pieces.size() && !merged; ++j) {
        Cell u = convex_union(pieces[i], pieces[j], tol, vol_tol);
        if (u.faces.empty()) continue;
        pieces[i] = std::move(u);
        pieces.erase(pieces.begin() + static_cast<long>(j));
        merged = true;
      }
    }
  }
  if (static_cast<int>(pieces.size()) > options.max_pieces) {
    throw ConvexDecompositionError("convex decomposition: needs " + std::to_string(pieces.size()) +
                                   " pieces, more than " + std::to_string(options.max_pieces));
  }
  std::vector<ConvexPiece> out;
  double total = 0.0;
  for (const Cell& c : pieces) {
    ConvexPiece p;
    p.vertices = c.v;
    for (const Plane& pl : c.planes) {
      p.plane_normals.push_back(pl.n);
      p.plane_offsets.push_back(pl.d);
    }
    p.volume = cell_volume(c);
    total += p.volume;
    out.push_back(std::move(p));
  }
  if (!(std::abs(total - mesh_vol) <= 1e-6 * std::abs(mesh_vol))) {
    throw ConvexDecompositionError("convex decomposition: the pieces hold " + std::to_string(total) +
                                   " m^3 but the mesh encloses " + std::to_string(mesh_vol) +
                                   " m^3 (is the mesh closed and oriented outwards?)");
  }
  return out;
}

std::string decomposition_failure(const std::string& why) {
  return "the shape is not convex and its automatic convex decomposition failed: " + why +
         "; give its convex pieces in 'pieces'";
}

}  // namespace teleprog::geometry
