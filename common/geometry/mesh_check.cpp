#include "common/geometry/mesh_check.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

namespace teleprog::geometry {
namespace {

// Every face's unit normal, after checking it: indices in range, no repeated vertex, an area
// above tol per metre of perimeter, planar within 10 tol. @throws MeshError naming the face.
std::vector<Vector3> face_normals(const std::vector<Vector3>& vertices,
                                  const std::vector<std::vector<int>>& loops, double tol) {
  const int nv = static_cast<int>(vertices.size());
  std::vector<Vector3> normals;
  for (std::size_t f = 0; f < loops.size(); ++f) {
    const auto& loop = loops[f];
    const std::string face = "face " + std::to_string(f);
    if (loop.size() < 3) throw MeshError(face + " has fewer than 3 vertices");
    for (std::size_t i = 0; i < loop.size(); ++i) {
      if (loop[i] < 0 || loop[i] >= nv) {
        throw MeshError(face + " refers to vertex " + std::to_string(loop[i]) +
                              " but there are " + std::to_string(nv) + " vertices");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (loop[i] == loop[j]) {
          throw MeshError(face + " repeats vertex " + std::to_string(loop[i]) +
                                " (degenerate face)");
        }
      }
    }
    const Vector3 nn = newell_normal(vertices, loop);
    double perimeter = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      perimeter += (vertices[loop[(i + 1) % loop.size()]] - vertices[loop[i]]).norm();
    }
    const double area = nn.norm() / 2.0;
    if (area <= tol * perimeter) {
      throw MeshError(face + " is degenerate (area " + std::to_string(area) +
                            " m^2: its vertices are collinear or coincide)");
    }
    const Vector3 unit = nn.normalized();
    for (int idx : loop) {
      const double off = unit.dot(vertices[idx] - vertices[loop[0]]);
      if (std::abs(off) > 10 * tol) {
        throw MeshError(face + " is not planar (vertex " + std::to_string(idx) + " is " +
                              std::to_string(off) + " m off its plane)");
      }
    }
    normals.push_back(unit);
  }
  return normals;
}

// A closed, consistently oriented 2-manifold: every directed edge in one face, its reverse in
// another, one fan of faces around each vertex. @throws MeshError naming the edge or vertex.
void check_closed_manifold(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& loops) {
  const int nv = static_cast<int>(vertices.size());
  std::unordered_map<std::uint64_t, int> half;
  for (std::size_t f = 0; f < loops.size(); ++f) {
    const auto& loop = loops[f];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const auto ins = half.emplace(half_edge_key(a, b), static_cast<int>(f));
      if (!ins.second) {
        throw MeshError("edge " + std::to_string(a) + "-" + std::to_string(b) +
                              " is used in the same direction by faces " +
                              std::to_string(ins.first->second) + " and " + std::to_string(f) +
                              ": non-manifold mesh or inconsistent face orientation");
      }
    }
  }
  std::vector<std::vector<int>> outgoing(nv);
  for (std::size_t f = 0; f < loops.size(); ++f) {
    const auto& loop = loops[f];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      if (!half.count(half_edge_key(b, a))) {
        throw MeshError("edge " + std::to_string(a) + "-" + std::to_string(b) +
                              " belongs to one face only (face " + std::to_string(f) +
                              "): the mesh is not closed");
      }
      outgoing[a].push_back(b);
    }
  }
  // One fan per vertex: walk around v through (v,b) -> face -> previous vertex a -> (v,a).
  auto prev_in_face = [&](int f, int vtx) {
    const auto& loop = loops[f];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      if (loop[i] == vtx) return loop[(i + loop.size() - 1) % loop.size()];
    }
    return -1;
  };
  for (int vtx = 0; vtx < nv; ++vtx) {
    if (outgoing[vtx].empty()) continue;
    std::size_t count = 0;
    int b = outgoing[vtx][0];
    do {
      const int f = half.at(half_edge_key(vtx, b));
      b = prev_in_face(f, vtx);
      ++count;
    } while (b != outgoing[vtx][0] && count <= outgoing[vtx].size());
    if (count != outgoing[vtx].size()) {
      throw MeshError("vertex " + std::to_string(vtx) + " " + to_string(vertices[vtx]) +
                            " is non-manifold (its faces form more than one fan)");
    }
  }
}

// Signed volume enclosed by the loops (positive for outward normals).
}  // namespace

double signed_volume(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& loops) {
  double volume = 0;
  for (const auto& loop : loops) {
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
      volume += vertices[loop[0]].dot(vertices[loop[i]].cross(vertices[loop[i + 1]])) / 6.0;
    }
  }
  return volume;
}


double bounding_box_diagonal(const std::vector<Vector3>& points) {
  if (points.empty()) return 0.0;
  Vector3 lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

Vector3 newell_normal(const std::vector<Vector3>& v, const std::vector<int>& loop) {
  Vector3 n = Vector3::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vector3& a = v[loop[i]];
    const Vector3& b = v[loop[(i + 1) % loop.size()]];
    n += (a - b).cross(a + b) * 0.5;  // same as the sum of a x b, better conditioned
  }
  return n;
}

ClosedMesh check_closed_mesh(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& loops,
                             double relative_tolerance) {
  const int nv = static_cast<int>(vertices.size());
  for (int i = 0; i < nv; ++i) {
    if (!vertices[i].allFinite()) throw MeshError("vertex " + std::to_string(i) + " is not finite");
  }
  if (loops.size() < 4) {
    throw MeshError("a closed polyhedron needs at least 4 faces, got " + std::to_string(loops.size()));
  }
  ClosedMesh m;
  const double diag = bounding_box_diagonal(vertices);
  m.tolerance_m = std::max(relative_tolerance * diag, 1e-15);
  const double tol = m.tolerance_m;
  m.normals = face_normals(vertices, loops, tol);
  check_closed_manifold(vertices, loops);
  m.volume_m3 = signed_volume(vertices, loops);
  if (m.volume_m3 < -tol * diag * diag) {
    throw MeshError("face normals point inward (signed volume " + std::to_string(m.volume_m3) +
                    " m^3); list each face counter-clockwise seen from outside");
  }
  if (m.volume_m3 <= tol * diag * diag) throw MeshError("the mesh encloses no volume");
  return m;
}

}  // namespace teleprog::geometry
