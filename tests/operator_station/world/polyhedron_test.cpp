// B-rep construction and validation (seed §5.1): boxes, convex hulls, meshes, OBJ files.
#include "operator_station/world/polyhedron.h"
#include "test_shapes.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

namespace teleprog::world {
namespace {

void expect_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected PolyhedronError containing '" << fragment << "'";
  } catch (const PolyhedronError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(TELEPROG_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Polyhedron, ABoxHasEightVerticesTwelveConvexEdgesAndSixOutwardFaces) {
  const Polyhedron P = Polyhedron::box({0.2, 0.4, 0.6});
  EXPECT_EQ(P.vertices().size(), 8u);
  EXPECT_EQ(P.edges().size(), 12u);
  EXPECT_EQ(P.faces().size(), 6u);
  EXPECT_TRUE(P.is_convex());
  EXPECT_NEAR(P.volume_m3(), 0.2 * 0.4 * 0.6, 1e-15);
  for (const auto& f : P.faces()) {
    EXPECT_GT(f.normal_O.dot(f.centroid_O), 0);  // outward: from the centre through the face
    EXPECT_EQ(f.loop.size(), 4u);
  }
  for (const auto& e : P.edges()) {
    EXPECT_EQ(e.convexity, Convexity::convex);
    EXPECT_NE(e.face_left, e.face_right);
    EXPECT_NEAR(P.edge_normal(static_cast<int>(&e - &P.edges()[0])).norm(), 1.0, 1e-15);
  }
  for (int v = 0; v < 8; ++v) {
    EXPECT_EQ(P.vertex_edges(v).size(), 3u);
    EXPECT_EQ(P.vertex_faces(v).size(), 3u);
  }
}

TEST(Polyhedron, TheHullOfRandomPointsIsClosedConvexAndContainsEveryPoint) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector3> pts;
    for (int i = 0; i < 200; ++i) pts.emplace_back(g(rng), g(rng), g(rng));
    const Polyhedron P = Polyhedron::convex_hull(pts);
    EXPECT_TRUE(P.is_convex());
    // Euler: V - E + F = 2 for a closed genus-0 surface.
    EXPECT_EQ(static_cast<long>(P.vertices().size()) - static_cast<long>(P.edges().size()) +
                  static_cast<long>(P.faces().size()),
              2);
    for (const auto& p : pts) {
      for (const auto& f : P.faces()) EXPECT_LE(f.normal_O.dot(p) - f.offset_m, 1e-9);
    }
  }
}

TEST(Polyhedron, EachFaceCarriesItsLoopInARightHandedInPlaneFrameAboutItsCentroid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vector3> pts;
  for (int i = 0; i < 60; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  for (const Polyhedron& P : {Polyhedron::box({0.1, 0.2, 0.3}), Polyhedron::convex_hull(pts)}) {
    for (const Face& F : P.faces()) {
      // Unit axes with u x v = n (1e-12: products of unit vectors).
      EXPECT_NEAR(F.u_O.norm(), 1, 1e-12);
      EXPECT_NEAR(F.v_O.norm(), 1, 1e-12);
      EXPECT_LT((F.u_O.cross(F.v_O) - F.normal_O).norm(), 1e-12);
      ASSERT_EQ(F.loop_2d.size(), F.loop.size());
      double area2 = 0;
      for (std::size_t i = 0; i < F.loop.size(); ++i) {
        const Vector3 back = F.centroid_O + F.loop_2d[i].x() * F.u_O + F.loop_2d[i].y() * F.v_O;
        EXPECT_LT((back - P.vertices()[F.loop[i]]).norm(), 1e-12) << "the vertex lies in the face's plane";
        const auto& a = F.loop_2d[i];
        const auto& b = F.loop_2d[(i + 1) % F.loop.size()];
        area2 += a.x() * b.y() - a.y() * b.x();
      }
      // Counter-clockwise in (u, v): positive signed area equal to the face's.
      EXPECT_NEAR(area2 / 2, F.area_m2, 1e-12);
    }
  }
}

TEST(Polyhedron, ATransformedBoxKeepsItsTwelveEdges) {
  const Polyhedron P = Polyhedron::box({0.1, 0.2, 0.3}).transformed(test::make({0.5, -0.2, 0.1}, {0.3, 0.2, 0.1}));
  EXPECT_EQ(P.vertices().size(), 8u);
  EXPECT_EQ(P.edges().size(), 12u);
  EXPECT_EQ(P.faces().size(), 6u);
  for (int v = 0; v < 8; ++v) EXPECT_EQ(P.vertex_edges(v).size(), 3u);
}

TEST(Polyhedron, HullTrianglesOnOneFaceAreMergedIntoOnePolygon) {
  std::vector<Vector3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back((i & 1) ? 1 : 0, (i & 2) ? 1 : 0, (i & 4) ? 1 : 0);
  pts.emplace_back(0.5, 0.5, 1.0);  // on the top face: not a vertex
  const Polyhedron P = Polyhedron::convex_hull(pts);
  EXPECT_EQ(P.faces().size(), 6u);
  EXPECT_EQ(P.vertices().size(), 8u);
}

TEST(Polyhedron, AVertexSetDeclaredConvexWithAnInteriorPointIsRejected) {
  std::vector<Vector3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back((i & 1) ? 1 : 0, (i & 2) ? 1 : 0, (i & 4) ? 1 : 0);
  pts.emplace_back(0.5, 0.5, 0.5);
  expect_error([&] { Polyhedron::convex_hull(pts, true); }, "vertex 8 (0.5, 0.5, 0.5) lies inside the hull");
  expect_error([&] { Polyhedron::convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}); }, "coplanar");
}

TEST(Polyhedron, ConcaveMeshesHaveConcaveEdgesAndVertices) {
  const Polyhedron groove = test::extrude_xz(test::groove_polygon(1.0), 0.5);
  EXPECT_FALSE(groove.is_convex());
  int concave = 0;
  for (const auto& e : groove.edges()) concave += e.convexity == Convexity::concave;
  EXPECT_EQ(concave, 1);  // the groove bottom
  const Polyhedron notch = test::notched_cube(1.0);
  EXPECT_NEAR(notch.volume_m3(), 7.0, 1e-12);
  int concave_vertices = 0, saddles = 0;
  for (std::size_t v = 0; v < notch.vertices().size(); ++v) {
    concave_vertices += notch.vertex_convexity(static_cast<int>(v)) == Convexity::concave;
    saddles += notch.vertex_convexity(static_cast<int>(v)) == Convexity::saddle;
  }
  EXPECT_EQ(concave_vertices, 1);  // the inside corner (1, 1, 1)
  EXPECT_EQ(saddles, 3);           // where each concave edge meets the outer faces
}

TEST(Polyhedron, BadMeshesAreRejectedWithTheReason) {
  test::MeshBuilder cube;
  const std::vector<std::vector<int>> loops = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                               {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Vector3> v;
  for (int i = 0; i < 8; ++i) v.emplace_back((i & 1) ? 1 : 0, (i & 2) ? 1 : 0, (i & 4) ? 1 : 0);
  EXPECT_NO_THROW(Polyhedron::from_mesh(v, loops));
  auto open = loops;
  open.pop_back();
  open.push_back({0, 2, 3, 1});
  open.pop_back();
  expect_error([&] { Polyhedron::from_mesh(v, std::vector<std::vector<int>>(loops.begin(), loops.end() - 1)); },
               "the mesh is not closed");
  auto inward = loops;
  for (auto& l : inward) std::reverse(l.begin(), l.end());
  expect_error([&] { Polyhedron::from_mesh(v, inward); }, "face normals point inward");
  auto degenerate = loops;
  degenerate.push_back({0, 1, 1});
  expect_error([&] { Polyhedron::from_mesh(v, degenerate); }, "repeats vertex 1 (degenerate face)");
  auto collinear = v;
  collinear.emplace_back(2, 0, 0);
  collinear.emplace_back(3, 0, 0);
  auto with_line = loops;
  with_line.push_back({0, 8, 9});
  expect_error([&] { Polyhedron::from_mesh(collinear, with_line); }, "is degenerate");
  auto twice = loops;
  twice.push_back(loops[0]);
  expect_error([&] { Polyhedron::from_mesh(v, twice); }, "non-manifold mesh or inconsistent");
  auto bad_index = loops;
  bad_index[0][0] = 12;
  expect_error([&] { Polyhedron::from_mesh(v, bad_index); }, "refers to vertex 12");
  auto warped = v;
  warped[0] = Vector3(0, 0, 0.1);
  expect_error([&] { Polyhedron::from_mesh(warped, loops); }, "is not planar");
}

TEST(Polyhedron, TwoCubesSharingOnlyAVertexAreNonManifold) {
  std::vector<Vector3> v;
  std::vector<std::vector<int>> loops;
  for (int c = 0; c < 2; ++c) {
    const int base = static_cast<int>(v.size());
    for (int i = 0; i < 8; ++i) {
      if (c == 1 && i == 0) continue;
      v.emplace_back(((i & 1) ? 1 : 0) + c, ((i & 2) ? 1 : 0) + c, ((i & 4) ? 1 : 0) + c);
    }
    auto idx = [&](int i) { return c == 0 ? i : (i == 0 ? 7 : base + i - 1); };
    for (const auto& l : std::vector<std::vector<int>>{{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}) {
      loops.push_back({idx(l[0]), idx(l[1]), idx(l[2]), idx(l[3])});
    }
  }
  expect_error([&] { Polyhedron::from_mesh(v, loops); }, "is non-manifold");
}

TEST(Polyhedron, ATriangulatedObjCubeLoadsAsSixQuads) {
  const std::string path = write_temp("world_test_cube.obj",
                                      "# cube\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\n"
                                      "v 0 1 1\nv 1 1 1\nvn 0 0 1\n"
                                      "f 1 3 4\nf 1 4 2\nf 5/1/1 6/1/1 8/1/1\nf 5//1 8//1 7//1\n"
                                      "f 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\n"
                                      "f -7 -5 -1\nf -7 -1 -3\n");
  const Polyhedron P = Polyhedron::load_obj(path, 0.5);
  EXPECT_EQ(P.faces().size(), 6u);
  EXPECT_EQ(P.edges().size(), 12u);
  EXPECT_NEAR(P.volume_m3(), 0.125, 1e-15);
}

TEST(Polyhedron, ObjErrorsNameTheFileAndLine) {
  const std::string path = write_temp("world_test_bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  expect_error([&] { Polyhedron::load_obj(path); }, path + ":3: face index 9 refers to a vertex not defined yet");
  const std::string open = write_temp("world_test_open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  expect_error([&] { Polyhedron::load_obj(open); }, "at least 4 faces");
  expect_error([&] { Polyhedron::load_obj("/nonexistent/x.obj"); }, "cannot open");
}

}  // namespace
}  // namespace teleprog::world
