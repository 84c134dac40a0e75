#pragma once
// Boundary representation of rigid polyhedra (seed §5.1): vertices, edges with their two adjacent
// faces, planar polygonal faces with outward normals and counter-clockwise vertex loops (seen from
// outside), adjacency, and convex/concave flags for edges and vertices.
//
// All coordinates are in the polyhedron's own frame O, metres. A Polyhedron is immutable once
// built; every builder validates its input and throws PolyhedronError naming the reason.

#include "common/geometry/pose.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleprog::world {

using geometry::Pose;
using geometry::Vector3;

/// Invalid geometry (open or non-manifold mesh, inward normals, degenerate face, non-convex set
/// declared convex, ...). what() states the reason in words, e.g. "edge 3-7 belongs to one face
/// only: the mesh is not closed".
class PolyhedronError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Local shape of the solid at an edge or vertex.
enum class Convexity : std::uint8_t {
  convex,   ///< the solid is locally convex (dihedral angle < pi inside the material)
  concave,  ///< locally concave (a groove edge, an inside corner)
  saddle,   ///< vertices only: both convex and concave incident edges
};
const char* to_string(Convexity c);

struct Edge {
  int v0 = -1, v1 = -1;  ///< endpoints; face_left's loop runs v0 -> v1, face_right's v1 -> v0
  int face_left = -1, face_right = -1;
  Convexity convexity = Convexity::convex;
};

struct Face {
  std::vector<int> loop;  ///< vertex indices, counter-clockwise seen from outside
  std::vector<int> edges;  ///< edge i joins loop[i] and loop[i+1]
  Vector3 normal_O = Vector3::UnitZ();  ///< outward unit normal
  double offset_m = 0.0;                ///< plane: normal_O . x = offset_m
  Vector3 centroid_O = Vector3::Zero();  ///< area centroid of the polygon
  double area_m2 = 0.0;
  bool convex_polygon = true;  ///< the polygon itself is convex (needed for clipping)
  /// In-plane axes with u_O x v_O = normal_O (u_O = normal_O.unitOrthogonal()), and the loop in
  /// them about the centroid: loop_2d[i] = (u_O . (p - c), v_O . (p - c)) for p = loop[i]
  /// (counter-clockwise). Contact polygons are clipped in these coordinates.
  Vector3 u_O = Vector3::UnitX(), v_O = Vector3::UnitY();
  std::vector<Eigen::Vector2d> loop_2d;
};

/// Tolerances used while building (scaled by the size of the shape, see Polyhedron::tolerance()).
struct BuildOptions {
  double relative_tolerance = 1e-9;  ///< distances below rel * (bounding-box diagonal) are zero
  bool merge_coplanar = true;        ///< merge adjacent coplanar faces into one polygon
};

class Polyhedron {
 public:
  Polyhedron() = default;

  // ---- builders (all throw PolyhedronError with the reason) ----

  /// Axis-aligned box centred at O with full side lengths size_m (all > 0).
  static Polyhedron box(const Vector3& size_m);
  /// Convex hull of a point set (robust incremental hull). Throws when fewer than 4 points, when
  /// they are (nearly) coplanar, or when `require_all_vertices` and some point lies strictly
  /// inside the hull (a vertex set declared convex that is not in convex position).
  static Polyhedron convex_hull(const std::vector<Vector3>& points_O,
                                bool require_all_vertices = false,
                                const BuildOptions& options = {});
  /// A closed, oriented, 2-manifold mesh from vertices and polygon loops (counter-clockwise seen
  /// from outside). Validates: indices in range, no degenerate or non-planar face, every edge in
  /// exactly two faces with opposite directions, one fan of faces per vertex, outward normals
  /// (positive volume). Coplanar neighbours are merged and unused vertices dropped.
  static Polyhedron from_mesh(const std::vector<Vector3>& vertices_O,
                              const std::vector<std::vector<int>>& loops,
                              const BuildOptions& options = {});
  /// Reads a mesh file with the common reader (common/geometry/mesh_file.h: Wavefront .obj, or
  /// .stl ASCII or binary, by the extension in any case) scaled by `scale`, then from_mesh(), so a
  /// file goes through the same validation as an inline mesh. STL corners are welded into shared
  /// vertices within options.relative_tolerance x the bounding-box diagonal; its triangles are
  /// then merged into polygons like any coplanar neighbours (a 12-triangle box has 6 faces).
  /// @throws PolyhedronError "FILE:LINE: reason" for a syntax error (ASCII STL, OBJ), "FILE:
  /// reason" for an unreadable file, an unsupported extension, a binary STL whose size does not
  /// match its triangle count, or any from_mesh() reason (for STL noting that faces count the
  /// facets and vertices the welded corners, from 0).
  static Polyhedron load_mesh_file(const std::string& path, double scale = 1.0,
                                   const BuildOptions& options = {});
  /// The same for a file read as Wavefront OBJ whatever its extension ("v x y z", "f i j k ..."
  /// with i, i/t, i/t/n, i//n and negative indices). @throws PolyhedronError as load_mesh_file.
  static Polyhedron load_obj(const std::string& path, double scale = 1.0,
                             const BuildOptions& options = {});

  /// The same shape with every vertex mapped through X_AO (A becomes the new frame).
  Polyhedron transformed(const Pose& X_AO) const;

  // ---- data ----
  const std::vector<Vector3>& vertices() const { return vertices_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const std::vector<Face>& faces() const { return faces_; }
  /// Edges and faces around vertex v.
  const std::vector<int>& vertex_edges(int v) const { return vertex_edges_[v]; }
  const std::vector<int>& vertex_faces(int v) const { return vertex_faces_[v]; }
  Convexity vertex_convexity(int v) const { return vertex_convexity_[v]; }
  /// True when every edge is convex (the solid is a convex polytope).
  bool is_convex() const { return convex_; }
  double volume_m3() const { return volume_m3_; }
  /// Bounding sphere (centre in O, radius) containing every vertex.
  const Vector3& sphere_center_O() const { return sphere_center_O_; }
  double sphere_radius_m() const { return sphere_radius_m_; }
  /// Length tolerance used when this shape was built (rel * bounding-box diagonal).
  double tolerance() const { return tolerance_m_; }

  // ---- feature geometry (frame O) ----
  /// Unit edge direction v0 -> v1.
  Vector3 edge_direction(int e) const;
  Vector3 edge_midpoint(int e) const;
  /// Feature normals (seed Figure 7): a face's outward normal; an edge's normalised sum of its
  /// two face normals; a vertex's angle-weighted sum of its face normals. They point out of the
  /// material for convex and concave features alike.
  Vector3 edge_normal(int e) const;
  Vector3 vertex_normal(int v) const;
  /// Index of a vertex maximising dir . v (support point), by scanning every vertex.
  int support(const Vector3& dir_O) const;
  /// The same by hill climbing along edges from vertex `start` (convex polyhedra only: a vertex
  /// with no better neighbour maximises a linear function over a convex polytope).
  int support_climb(const Vector3& dir_O, int start) const;

 private:
  void finish(double tolerance_m);

  std::vector<Vector3> vertices_;
  std::vector<Edge> edges_;
  std::vector<Face> faces_;
  std::vector<std::vector<int>> vertex_edges_;
  std::vector<std::vector<int>> vertex_faces_;
  // Vertex adjacency in one flat array (support_climb's inner loop): the neighbours of v are
  // neighbours_[neighbour_begin_[v] .. neighbour_begin_[v + 1]).
  std::vector<int> neighbour_begin_, neighbours_;
  std::vector<Convexity> vertex_convexity_;
  bool convex_ = true;
  double volume_m3_ = 0.0;
  Vector3 sphere_center_O_ = Vector3::Zero();
  double sphere_radius_m_ = 0.0;
  double tolerance_m_ = 0.0;
};

/// Exact closest points between two *convex* polytopes by enumerating feature pairs (vertex/face
/// and edge/edge). O(V*F + E*E): a reference for tests and a certifier for small shapes, not for
/// the hot path. Returns the distance (0 when they overlap, detected by a separating-axis test)
/// and the closest points in W.
struct ExactDistance {
  double distance_m = 0.0;
  bool overlapping = false;
  Vector3 p_A_W = Vector3::Zero();
  Vector3 p_B_W = Vector3::Zero();
};
ExactDistance exact_convex_distance(const Polyhedron& A, const Pose& X_WA, const Polyhedron& B,
                                    const Pose& X_WB);

/// Closest points of segments [p0,p1] and [q0,q1] (Ericson 5.1.9); returns squared distance.
double closest_points_segments(const Vector3& p0, const Vector3& p1, const Vector3& q0,
                               const Vector3& q1, Vector3& c_p, Vector3& c_q);

}  // namespace teleprog::world
