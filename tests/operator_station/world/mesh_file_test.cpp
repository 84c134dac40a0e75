// Mesh files (common/geometry/mesh_file.h) through the B-rep builder: STL, ASCII and binary, loads
// like the OBJ of the same triangulation (corners welded, coplanar triangles merged), and bad STL
// input is rejected naming the file and what was expected.
#include "common/geometry/mesh_file.h"
#include "operator_station/world/polyhedron.h"
#include "tests/operator_station/world/stl_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace teleprog::world {
namespace {

using test_stl::ascii_stl;
using test_stl::binary_stl;
using test_stl::obj_of;
using test_stl::Triangle;
using test_stl::unit_cube_triangles;
using test_stl::unit_tetrahedron_triangles;
using test_stl::write_file;

// The message of the PolyhedronError `f` throws ("" when it throws none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PolyhedronError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(text, fragment) \
  EXPECT_NE(std::string(text).find(fragment), std::string::npos) << "in: " << (text)

void expect_same_solid(const Polyhedron& a, const Polyhedron& b) {
  EXPECT_EQ(a.vertices().size(), b.vertices().size());
  EXPECT_EQ(a.edges().size(), b.edges().size());
  EXPECT_EQ(a.faces().size(), b.faces().size());
  EXPECT_EQ(a.is_convex(), b.is_convex());
  EXPECT_NEAR(a.volume_m3(), b.volume_m3(), 1e-15);
}

TEST(StlFile, AnAsciiCubeLoadsAsSixQuadsLikeTheObjOfTheSameTriangulation) {
  const auto cube = unit_cube_triangles();
  const Polyhedron stl = Polyhedron::load_mesh_file(write_file("cube_ascii.stl", ascii_stl(cube)), 0.5);
  const Polyhedron obj = Polyhedron::load_mesh_file(write_file("cube_ascii.obj", obj_of(cube)), 0.5);
  EXPECT_EQ(stl.vertices().size(), 8u);
  EXPECT_EQ(stl.edges().size(), 12u);
  EXPECT_EQ(stl.faces().size(), 6u);  // the 12 triangles merged pairwise into quads
  for (const auto& f : stl.faces()) EXPECT_EQ(f.loop.size(), 4u);
  EXPECT_TRUE(stl.is_convex());
  EXPECT_NEAR(stl.volume_m3(), 0.125, 1e-15);
  expect_same_solid(stl, obj);
}

TEST(StlFile, ABinaryCubeLoadsLikeTheObjOfTheSameTriangulation) {
  const auto cube = unit_cube_triangles();
  const Polyhedron stl = Polyhedron::load_mesh_file(write_file("cube_binary.stl", binary_stl(cube)), 2.0);
  const Polyhedron obj = Polyhedron::load_mesh_file(write_file("cube_binary.obj", obj_of(cube)), 2.0);
  EXPECT_NEAR(stl.volume_m3(), 8.0, 1e-12);
  EXPECT_EQ(stl.faces().size(), 6u);
  expect_same_solid(stl, obj);
}

TEST(StlFile, ABinaryFileWhoseHeaderStartsWithSolidIsStillReadAsBinary) {
  const std::string path = write_file("cube_solid_header.stl", binary_stl(unit_cube_triangles(), "solid cube"));
  const geometry::MeshData mesh = geometry::read_stl_file(path);
  EXPECT_TRUE(mesh.binary);
  EXPECT_EQ(mesh.vertices_m.size(), 8u);
  EXPECT_EQ(Polyhedron::load_mesh_file(path).faces().size(), 6u);
}

TEST(StlFile, ATetrahedronsTwelveCornersAreWeldedIntoFourSharedVertices) {
  const auto tetra = unit_tetrahedron_triangles();
  for (const std::string& bytes : {ascii_stl(tetra), binary_stl(tetra)}) {
    const std::string path = write_file("tetra.stl", bytes);
    const geometry::MeshData mesh = geometry::read_stl_file(path, 0.1);
    EXPECT_EQ(mesh.format, geometry::MeshFormat::kStl);
    ASSERT_EQ(mesh.vertices_m.size(), 4u);
    ASSERT_EQ(mesh.faces.size(), 4u);
    EXPECT_EQ(mesh.faces[0], (std::vector<int>{0, 1, 2}));  // vertices in order of first use
    EXPECT_EQ(mesh.faces[3], (std::vector<int>{2, 1, 3}));
    const Polyhedron stl = Polyhedron::load_mesh_file(path, 0.1);
    const Polyhedron obj = Polyhedron::load_obj(write_file("tetra.obj", obj_of(tetra)), 0.1);
    EXPECT_EQ(stl.faces().size(), 4u);
    EXPECT_EQ(stl.edges().size(), 6u);
    EXPECT_NEAR(stl.volume_m3(), 0.001 / 6, 1e-15);
    expect_same_solid(stl, obj);
  }
}

TEST(StlFile, CornersWithinTheWeldToleranceBecomeOneVertexAndFartherOnesDoNot) {
  // The tolerance is 1e-9 x the bounding-box diagonal (sqrt(3) m here, so 1.7e-9 m).
  auto cube = unit_cube_triangles();
  cube[5][2][0] += 1e-12;  // a corner of (0, 0, 1) in the 6th triangle, off by 1e-12 m
  const geometry::MeshData near = geometry::read_stl_file(write_file("cube_near.stl", ascii_stl(cube)));
  EXPECT_EQ(near.vertices_m.size(), 8u);
  EXPECT_EQ(near.vertices_m[4], geometry::Vector3(0, 0, 1));  // the first occurrence is kept
  EXPECT_EQ(Polyhedron::load_mesh_file(write_file("cube_near.stl", ascii_stl(cube))).faces().size(), 6u);

  cube[5][2][0] += 1e-6;  // now a distinct vertex: the mesh has a crack
  const std::string far = write_file("cube_far.stl", ascii_stl(cube));
  EXPECT_EQ(geometry::read_stl_file(far).vertices_m.size(), 9u);
  const std::string e = error_of([&] { Polyhedron::load_mesh_file(far); });
  EXPECT_CONTAINS(e, far + ": edge ");
  EXPECT_CONTAINS(e, "the mesh is not closed");
  EXPECT_CONTAINS(e, "(STL: faces are the facets in file order");
}

TEST(StlFile, TheWindingOrientsTheFacetsAndTheStoredNormalsAreIgnored) {
  auto cube = unit_cube_triangles();
  std::string text = ascii_stl(cube);
  for (std::size_t at = text.find("normal 0 0 0"); at != std::string::npos; at = text.find("normal 0 0 0", at)) {
    text.replace(at, 12, "normal 0 0 -1");  // wrong for most facets: ignored
  }
  EXPECT_EQ(Polyhedron::load_mesh_file(write_file("cube_normals.stl", text)).faces().size(), 6u);
  for (auto& t : cube) std::swap(t[1], t[2]);  // every facet clockwise: inward normals
  const std::string inward = write_file("cube_inward.stl", binary_stl(cube));
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file(inward); }), "face normals point inward");
}

TEST(StlFile, OpenAndNonManifoldStlMeshesAreRejectedLikeObj) {
  auto cube = unit_cube_triangles();
  cube.pop_back();
  const std::string open = write_file("cube_open.stl", ascii_stl(cube));
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file(open); }), "the mesh is not closed");
  cube = unit_cube_triangles();
  cube.push_back(cube[0]);
  const std::string twice = write_file("cube_twice.stl", binary_stl(cube));
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file(twice); }),
                  "non-manifold mesh or inconsistent face orientation");
  auto flat = unit_tetrahedron_triangles();
  flat[3][2] = {0.5, 0.5, 0};  // collinear corners (1,0,0), (0,1,0), (0.5,0.5,0): zero area
  const std::string sliver = write_file("tetra_sliver.stl", ascii_stl(flat));
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file(sliver); }), "is degenerate");
}

TEST(StlFile, ATriangleWithTwoCoincidentCornersIsRejectedNamingItsLine) {
  auto tetra = unit_tetrahedron_triangles();
  tetra[1][2] = tetra[1][0];
  const std::string path = write_file("tetra_degenerate.stl", ascii_stl(tetra));
  // facet 1 starts on line 9 (solid, then 7 lines per facet).
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(path); }),
            path + ":9: facet 1 is degenerate: its 1st and 3rd corners coincide (corners closer than "
                   "1.73205e-09 m are welded)");
  const std::string binary = write_file("tetra_degenerate_binary.stl", binary_stl(tetra));
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file(binary); }),
                  binary + ": triangle 1 (byte 134) is degenerate: its 1st and 3rd corners coincide");
}

TEST(StlFile, ATruncatedBinaryFileIsRejectedWithTheSizeItNeeds) {
  const std::string full = binary_stl(unit_cube_triangles());
  const std::string cut = write_file("cube_cut.stl", full.substr(0, full.size() - 30));
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(cut); }),
            cut + ": truncated binary STL: the header declares 12 triangles (84 + 50 x 12 = 684 bytes) "
                  "but the file has 654 bytes");
  const std::string header_only = write_file("cube_header.stl", full.substr(0, 60));
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(header_only); }),
            header_only + ": truncated binary STL: the file has 60 bytes, expected at least 84 (an "
                          "80-byte header and a uint32 triangle count)");
  const std::string solid_header = write_file("cube_cut_solid.stl", binary_stl(unit_cube_triangles(), "solid x").substr(0, 600));
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file(solid_header); }),
                  "but the file has 600 bytes (it starts with 'solid' but is not ASCII STL text: it holds NUL bytes)");
}

TEST(StlFile, ABinaryCountThatDoesNotMatchTheFileSizeIsRejected) {
  const std::string longer = write_file("cube_count.stl", binary_stl(unit_cube_triangles(), "part", 11));
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(longer); }),
            longer + ": binary STL size does not match its triangle count: the header declares 11 "
                     "triangles (84 + 50 x 11 = 634 bytes) but the file has 684 bytes");
  const std::string huge = write_file("cube_huge.stl", binary_stl(unit_cube_triangles(), "part", 4000000000LL));
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file(huge); }),
                  ": truncated binary STL: the header declares 4000000000 triangles");
  const std::string none = write_file("none.stl", binary_stl({}));
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(none); }), none + ": binary STL with no triangles");
}

TEST(StlFile, NonFiniteCoordinatesAreRejectedNamingTheTriangleOrLine) {
  auto cube = unit_cube_triangles();
  cube[3][1][0] = std::numeric_limits<double>::quiet_NaN();
  const std::string binary = write_file("cube_nan.stl", binary_stl(cube));
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(binary); }),
            binary + ": triangle 3 (byte 234): the 2nd corner (nan, 1, 1) is not finite");
  cube = unit_cube_triangles();
  cube[0][1][0] = 1e30;  // finite as float32, but not once scaled by 1e300
  const std::string big = write_file("cube_big.stl", binary_stl(cube));
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(big, 1e300); }),
            big + ": triangle 0 (byte 84): the 2nd corner (1e+30, 1, 0) is not finite after scaling");
  std::string text = ascii_stl(unit_cube_triangles());
  text.replace(text.find("vertex 1 1 0"), 12, "vertex 1 inf 0");
  const std::string ascii = write_file("cube_inf.stl", text);
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(ascii); }),
            ascii + ":6: vertex coordinates are not finite");
  text.replace(text.find("vertex 1 inf 0"), 14, "vertex 1 1e999 0");
  const std::string overflow = write_file("cube_overflow.stl", text);
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(overflow); }),
            overflow + ":6: number '1e999' is out of range");
}

TEST(StlFile, MalformedAsciiIsRejectedWithTheLineAndWhatWasExpected) {
  const std::string good = ascii_stl(unit_tetrahedron_triangles(), "t");
  struct Case {
    std::string from, to;  // replace the first `from` in the good file by `to`
    std::string message;   // expected "PATH:" + message
  };
  const std::vector<Case> cases = {
      {"outer loop", "loop", ":3: expected 'outer', found 'loop'"},
      {"facet normal 0 0 0\n", "facet 0 0 0\n", ":2: expected 'normal', found '0'"},
      {"vertex 1 0 0", "vertex 1 zero 0", ":6: expected a vertex coordinate y, found 'zero'"},
      {"vertex 1 0 0", "vertex 1 0", ":7: expected a vertex coordinate z, found 'endloop'"},
      {"    endloop\n", "      vertex 1 1 1\n    endloop\n", ":7: a facet must have exactly 3 vertices (found a 4th)"},
      {"      vertex 0 1 0\n", "", ":6: a facet needs 3 vertices, found 2"},
      {"endfacet", "endfacets", ":8: expected 'endfacet', found 'endfacets'"},
      {"  facet normal", "  face normal", ":2: expected 'facet' or 'endsolid', found 'face'"},
      {"endsolid t\n", "", ":30: unexpected end of file, expected 'facet' or 'endsolid'"},
      {"endsolid t\n", "endsolid t\nsolid u\n", ":31: a second 'solid': one solid per STL file"},
      {"endsolid t\n", "endsolid t\n% trailer\n", ":31: expected the end of the file after 'endsolid', found '%'"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::string text = good;
    const auto at = text.find(cases[i].from);
    ASSERT_NE(at, std::string::npos) << cases[i].from;
    text.replace(at, cases[i].from.size(), cases[i].to);
    const std::string path = write_file("bad_" + std::to_string(i) + ".stl", text);
    EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(path); }), path + cases[i].message) << "case " << i;
  }
  const std::string empty_solid = write_file("empty_solid.stl", "solid nothing\nendsolid nothing\n");
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(empty_solid); }), empty_solid + ":2: the solid has no facets");
  const std::string empty = write_file("empty.stl", "");
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(empty); }), empty + ": the STL file is empty");
}

TEST(StlFile, UpperCaseKeywordsAndExtensionsAreAccepted) {
  std::string text = ascii_stl(unit_tetrahedron_triangles());
  for (const char* w : {"solid", "facet normal", "outer loop", "vertex", "endloop", "endfacet", "endsolid"}) {
    std::string upper = w;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    for (std::size_t at = text.find(w); at != std::string::npos; at = text.find(w, at + 1)) {
      if (at == 0 || text[at - 1] == ' ' || text[at - 1] == '\n') text.replace(at, upper.size(), upper);
    }
  }
  const std::string path = write_file("TETRA.STL", text);
  EXPECT_NEAR(Polyhedron::load_mesh_file(path).volume_m3(), 1.0 / 6, 1e-15);
}

TEST(MeshFile, TheFormatComesFromTheFileNameExtensionInAnyCase) {
  EXPECT_EQ(geometry::mesh_format_from_path("a/b.obj"), geometry::MeshFormat::kObj);
  EXPECT_EQ(geometry::mesh_format_from_path("b.OBJ"), geometry::MeshFormat::kObj);
  EXPECT_EQ(geometry::mesh_format_from_path("b.Stl"), geometry::MeshFormat::kStl);
  EXPECT_FALSE(geometry::mesh_format_from_path("b.ply"));
  EXPECT_FALSE(geometry::mesh_format_from_path("meshes.stl/part"));
  EXPECT_EQ(geometry::mesh_file_extension("meshes.stl/part"), "");
  EXPECT_EQ(geometry::mesh_file_extension("x/part.ply"), ".ply");
  const std::string ply = write_file("part.ply", "ply\n");
  EXPECT_EQ(error_of([&] { Polyhedron::load_mesh_file(ply); }),
            ply + ": unsupported mesh format '.ply' (expected Wavefront .obj or STL .stl)");
  EXPECT_CONTAINS(error_of([&] { Polyhedron::load_mesh_file("/nonexistent/x.stl"); }),
                  "/nonexistent/x.stl: cannot open the STL file");
}

}  // namespace
}  // namespace teleprog::world
