#pragma once
// Checks of a closed polyhedral mesh given as vertices and face loops (an OBJ/STL file, an inline
// mesh of a scenario): every face a planar polygon with an area, the faces a closed, consistently
// oriented 2-manifold, the normals pointing outward. Both sites run them (the station's B-rep,
// the scenario loader before a convex decomposition), so a broken mesh gets the same message
// naming its face, edge or vertex wherever it is read.

#include "common/geometry/pose.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleprog::geometry {

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the checks computed on the way.
struct ClosedMesh {
  std::vector<Vector3> normals;  ///< per face, unit, outward
  double volume_m3 = 0;          ///< enclosed volume, > 0
  double tolerance_m = 0;        ///< the length below which the checks count a size as zero
};

/// The directed edge a -> b of a face loop as one key (the half-edge maps of mesh code).
inline std::uint64_t half_edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

/// Diagonal of the points' axis-aligned bounding box (0 for none) [m].
double bounding_box_diagonal(const std::vector<Vector3>& points);
/// Newell normal of a face loop (not normalised): twice the area times the unit normal.
Vector3 newell_normal(const std::vector<Vector3>& vertices, const std::vector<int>& loop);
/// Signed volume enclosed by the loops (positive for outward normals) [m^3].
double signed_volume(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& loops);

/// Checks the mesh with the tolerance relative_tolerance x its bounding-box diagonal (at least
/// 1e-15 m): finite vertices, at least 4 faces, each face with 3 or more distinct vertices in
/// range, an area, planar; a closed, consistently oriented 2-manifold (one fan of faces around
/// each vertex); outward normals and a volume. @throws MeshError naming the face, edge or vertex.
ClosedMesh check_closed_mesh(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& loops,
                             double relative_tolerance = 1e-9);

}  // namespace teleprog::geometry
