#pragma once
// Exact convex decomposition of a closed polyhedral mesh, for meshes given without their
// `pieces:` (seed §5.3's distance works on convex vertex sets, so a concave object needs its
// convex pieces). Shared by the station's scene
// loader (operator_station/world) and the workcell's (common/scenario), which both need convex
// pieces: FCL's GJK and Bullet's convex hulls.
//
// Method: a binary space partition by the mesh's own face planes. The start cell is the
// mesh's bounding box cut by every face plane that has the whole mesh behind it (the hull
// facets that are faces). A cell that a face crosses is split by that face's plane; a cell that
// no face crosses lies entirely inside or outside the solid, decided by the winding number of
// its centroid. The inside cells partition the solid exactly (their union is the solid, their
// interiors are disjoint). Adjacent pieces are then merged while their union stays convex (the
// union is convex exactly when the intersection of the face half-spaces containing both has
// their combined volume), so an L-bracket gives 2 pieces, a U-channel 3.
//
// Plain function: no printing, no globals. Units: the mesh's (metres in the project).

#include "common/geometry/pose.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace teleprog::geometry {

class ConvexDecompositionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ConvexDecompositionOptions {
  /// Geometric tolerance as a fraction of the bounding-box diagonal (points within it of a
  /// plane count as on it).
  double relative_tolerance = 1e-9;
  /// Upper bound on the partition's leaf cells (inside and outside), a guard against meshes
  /// (finely tessellated concave surfaces) whose exact decomposition would be huge.
  int max_cells = 4000;
  /// Upper bound on the pieces after merging.
  int max_pieces = 64;
};

/// One convex piece, in the mesh frame: its corners, its bounding planes (outward unit normal
/// n_i and offset d_i: the piece is every x with n_i . x <= d_i) and its volume [m^3].
struct ConvexPiece {
  std::vector<Vector3> vertices;
  std::vector<Vector3> plane_normals;
  std::vector<double> plane_offsets;
  double volume = 0.0;
  /// True when x is inside or within tol_m of every bounding plane.
  bool contains(const Vector3& x, double tol_m = 0.0) const;
};

/// Signed volume enclosed by a closed mesh whose polygon faces (vertex indices) are listed
/// counter-clockwise seen from outside; positive for a correctly oriented closed mesh.
double mesh_volume(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& faces);

/// Convex pieces whose union is the solid bounded by the mesh (closed, outward-oriented, planar
/// polygon faces; the caller validates the mesh). A convex mesh gives one piece.
/// @throws ConvexDecompositionError when a directed edge lacks exactly one opposite (the mesh
/// is not closed and consistently oriented), the partition would exceed max_cells or the merged
/// pieces max_pieces ("needs more than N ..."), or the pieces' volume differs from the mesh's
/// by more than 1e-6 of it (e.g. faces oriented inwards).
std::vector<ConvexPiece> convex_decomposition(const std::vector<Vector3>& vertices,
                                              const std::vector<std::vector<int>>& faces,
                                              const ConvexDecompositionOptions& options = {});

/// What the scene loaders say when a non-convex shape given without pieces cannot be decomposed
/// (`why`: the exception's message).
std::string decomposition_failure(const std::string& why);

}  // namespace teleprog::geometry
