#pragma once
// Polyhedral mesh files read into plain vertex and face lists: the one reader of mesh file formats,
// shared by the station's B-rep builder (operator_station/world, Polyhedron::load_mesh_file) and the
// workcell's scenario loader (common/scenario), so each format is parsed in one place.
//
// Formats (chosen by the file name's extension, case-insensitive):
//   .obj  Wavefront OBJ: "v x y z", "f i j k ..." with i, i/t, i/t/n, i//n and negative indices;
//         vt vn vp o g s usemtl mtllib ignored; l and p (not solids) and unknown statements rejected.
//   .stl  STL, ASCII ("solid NAME / facet normal nx ny nz / outer loop / vertex x y z (3x) /
//         endloop / endfacet / endsolid", keywords case-insensitive) or binary (80-byte header,
//         uint32 triangle count, 50 bytes per triangle: float32 normal, 3 float32 corners, uint16
//         attribute; little-endian). A file is read as binary when its size is exactly
//         84 + 50 x count, else as ASCII when it starts with "solid" and holds no NUL byte, else as
//         binary (and then rejected for its size). The stored facet normals are ignored: the
//         orientation is the corners' winding (counter-clockwise seen from outside), as for OBJ.
//         STL repeats every corner in each triangle, so corners are welded into shared vertices:
//         a corner becomes the first earlier vertex (in file order) within
//         weld_relative_tolerance x (diagonal of the bounding box of all corners), exactly equal
//         corners always; a triangle two of whose corners weld together is rejected (degenerate).
//
// Coordinates are the file's numbers times `scale` (file unit to metres), in the mesh's own frame.
// The reader checks syntax, index ranges and finiteness only; whether the faces form a closed,
// oriented 2-manifold is for the caller (world::Polyhedron::from_mesh).

#include "common/geometry/pose.h"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleprog::geometry {

/// A mesh file that cannot be read. what() names the file and, for text formats, the line:
/// "part.stl:12: expected 'outer loop', found 'vertex'"; binary STL names the triangle and byte.
class MeshFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MeshFormat { kObj, kStl };

/// "OBJ" or "STL".
const char* to_string(MeshFormat format);

/// The format named by the extension of the file name (the part after the last '/'): ".obj" or
/// ".stl" in any letter case; nullopt for anything else (no extension included).
std::optional<MeshFormat> mesh_format_from_path(const std::string& path);

/// The extension of the file name including the dot (e.g. ".ply"), "" when there is none.
std::string mesh_file_extension(const std::string& path);

/// Default relative weld tolerance for STL corners (the same 1e-9 x bounding-box diagonal the
/// B-rep builder uses as its length tolerance, world::BuildOptions::relative_tolerance).
inline constexpr double kDefaultWeldRelativeTolerance = 1e-9;

/// Vertices and polygonal faces of a mesh file, in the file's order.
struct MeshData {
  std::vector<Vector3> vertices_m;       ///< scaled coordinates, mesh frame [m]
  std::vector<std::vector<int>> faces;   ///< 0-based indices into vertices_m, file winding
  MeshFormat format = MeshFormat::kObj;
  bool binary = false;  ///< a binary STL file
};

/// Reads a Wavefront OBJ file (see above). @throws MeshFileError "PATH: cannot open the OBJ
/// file", "PATH: scale must be positive and finite", or "PATH:LINE: reason" (bad number, face
/// index out of range or not defined yet, fewer than 3 indices, non-finite coordinates, unknown
/// statement).
MeshData read_obj_file(const std::string& path, double scale = 1.0);

/// Reads an STL file, ASCII or binary (see above), welding corners into shared vertices.
/// @throws MeshFileError naming the file: cannot open; scale or tolerance not positive/finite;
/// binary: shorter than 84 bytes, size not 84 + 50 x (declared count), no triangles, non-finite
/// coordinates ("triangle 3 (byte 234): ..."); ASCII: "PATH:LINE: expected X, found Y",
/// non-finite coordinates, a facet with other than 3 vertices, no facets, text after endsolid;
/// both: a degenerate triangle (two corners welded together).
MeshData read_stl_file(const std::string& path, double scale = 1.0,
                       double weld_relative_tolerance = kDefaultWeldRelativeTolerance);

/// A mesh check's reason about the mesh read from `path`: "PATH: reason", and for an STL file what
/// its face and vertex numbers count (STL has no numbers of its own).
std::string mesh_file_error(const std::string& path, const std::string& reason);

/// Reads an OBJ or STL file according to mesh_format_from_path(path).
/// @throws MeshFileError "PATH: unsupported mesh format '.ply' (expected Wavefront .obj or STL
/// .stl)", or any error of read_obj_file / read_stl_file.
MeshData read_mesh_file(const std::string& path, double scale = 1.0,
                        double weld_relative_tolerance = kDefaultWeldRelativeTolerance);

}  // namespace teleprog::geometry
