// Scene loading (seed §5.1, §4.7): the example scenario, and bad input rejected at load with the
// file, the field and the reason.
#include "operator_station/world/scene.h"
#include "operator_station/world/world.h"
#include "tests/operator_station/world/stl_files.h"

#include <gtest/gtest.h>

#include <fstream>

namespace teleprog::world {
namespace {

Scene load_text(const std::string& yaml) {
  const config::Document doc = config::load_string(yaml, "scene.yaml");
  return load_scene(doc.root()["scene"], TELEPROG_BINARY_DIR);
}

// Expects a config::Error whose message contains `file:line` context, `field` and `reason`.
void expect_rejected(const std::string& yaml, const std::string& field, const std::string& reason) {
  try {
    load_text(yaml);
    ADD_FAILURE() << "expected config::Error for " << field;
  } catch (const config::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("scene.yaml:", 0), 0u) << what;
    EXPECT_GT(e.line(), 0) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

const char* kCube =
    "vertices_m: [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[0,0,1],[1,0,1],[0,1,1],[1,1,1]]\n";

std::string mesh_object(const std::string& faces, const std::string& extra = "") {
  return std::string("scene:\n  objects:\n    - name: thing\n      shape:\n        type: mesh\n        ") +
         kCube + "        faces: " + faces + "\n" + extra;
}

const std::string kCubeFaces = "[[0,2,3,1],[4,5,7,6],[0,1,5,4],[2,6,7,3],[0,4,6,2],[1,3,7,5]]";

TEST(SceneLoad, TheExampleScenarioLoadsTableWallAndBlock) {
  const Scene s =
      load_scene_file(std::string(TELEPROG_SOURCE_DIR) + "/scenarios/examples/world_check_example.yaml");
  ASSERT_EQ(s.objects.size(), 3u);
  const Object* block = s.find("block");
  ASSERT_NE(block, nullptr);
  EXPECT_FALSE(block->fixed);
  EXPECT_TRUE(block->movable);
  EXPECT_DOUBLE_EQ(*block->mass_kg, 0.2);
  EXPECT_DOUBLE_EQ(block->friction, 0.6);
  EXPECT_EQ(block->shape.faces().size(), 6u);
  EXPECT_TRUE(s.find("table")->fixed);
  ASSERT_EQ(s.wanted.size(), 2u);
  EXPECT_EQ(s.wanted[1].second, "wall");
  // The block rests 0.1 mm above the table: an initial face/face contact.
  World w(s, WorldParams{}, block->X_WO);
  w.grasp("block");
  const StepResult& r = w.evaluate();
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::face_face);
  EXPECT_EQ(w.body_name(r.contacts[0].f2.object), "table");
}

TEST(SceneLoad, TheSchemasBracketExampleLoadsAConcaveObjMeshWithItsConvexPieces) {
  const Scene s =
      load_scene_file(std::string(TELEPROG_SOURCE_DIR) + "/scenarios/examples/bracket_example.yaml");
  const Object* bracket = s.find("bracket");
  ASSERT_NE(bracket, nullptr);
  // The L outline extruded 20 mm: 12 vertices, 18 edges, 8 faces (two concave hexagons); the
  // inner corner's edge is concave, so the shape is not convex.
  EXPECT_EQ(bracket->shape.vertices().size(), 12u);
  EXPECT_EQ(bracket->shape.edges().size(), 18u);
  EXPECT_EQ(bracket->shape.faces().size(), 8u);
  EXPECT_FALSE(bracket->shape.is_convex());
  EXPECT_EQ(bracket->pieces.size(), 2u);
  // Millimetres scaled to metres: the upright's top at 0.1 m.
  double top = 0;
  for (const auto& v : bracket->shape.vertices()) top = std::max(top, v.z());
  EXPECT_NEAR(top, 0.1, 1e-12);
}

TEST(SceneLoad, AnInlineMeshWithOutwardFacesLoads) {
  const Scene s = load_text(mesh_object(kCubeFaces));
  EXPECT_EQ(s.objects[0].shape.faces().size(), 6u);
  EXPECT_EQ(s.objects[0].pieces.size(), 1u);
}

TEST(SceneLoad, UnknownShapeTypesAreRejected) {
  expect_rejected("scene:\n  objects:\n    - name: ball\n      shape: {type: sphere, radius_m: 1}\n",
                  "objects[0].shape.type", "unknown shape type 'sphere' (expected box, convex or mesh)");
}

TEST(SceneLoad, NanAndInfinitePosesAreRejected) {
  expect_rejected("scene:\n  objects:\n    - name: b\n      shape: {type: box, size_m: [1,1,1]}\n"
                  "      pose: {xyz_m: [0, .nan, 0]}\n",
                  "objects[0].pose.xyz_m", "finite");
  expect_rejected("scene:\n  objects:\n    - name: b\n      shape: {type: box, size_m: [1,1,1]}\n"
                  "      pose: {rpy_rad: [0, 0, .inf]}\n",
                  "objects[0].pose.rpy_rad", "finite");
}

TEST(SceneLoad, OpenMeshesAreRejected) {
  expect_rejected(mesh_object("[[0,2,3,1],[4,5,7,6],[0,1,5,4],[2,6,7,3],[0,4,6,2]]"),
                  "objects[0].shape", "the mesh is not closed");
}

TEST(SceneLoad, InwardNormalsAreRejected) {
  expect_rejected(mesh_object("[[1,3,2,0],[6,7,5,4],[4,5,1,0],[3,7,6,2],[2,6,4,0],[5,7,3,1]]"),
                  "objects[0].shape", "face normals point inward");
}

TEST(SceneLoad, DegenerateFacesAreRejected) {
  expect_rejected(mesh_object("[[0,2,3,1],[4,5,7,6],[0,1,5,4],[2,6,7,3],[0,4,6,2],[1,3,7,5],[0,0,1]]"),
                  "objects[0].shape", "degenerate face");
}

TEST(SceneLoad, NonManifoldMeshesAreRejected) {
  expect_rejected(mesh_object(kCubeFaces.substr(0, kCubeFaces.size() - 1) + ",[0,2,3,1]]"),
                  "objects[0].shape", "non-manifold");
}

TEST(SceneLoad, AConvexDeclarationThatIsNotConvexIsRejected) {
  expect_rejected("scene:\n  objects:\n    - name: b\n      shape:\n        type: convex\n        "
                  "vertices_m: [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[0,0,1],[1,0,1],[0,1,1],[1,1,1],"
                  "[0.5,0.5,0.5]]\n",
                  "objects[0].shape", "the shape declared convex is not convex");
  // An L-shaped prism declared convex.
  const std::string l_shape =
      "scene:\n  objects:\n    - name: l\n      shape:\n        type: mesh\n        convex: true\n"
      "        vertices_m: [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],"
      "[0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]]\n"
      "        faces: [[0,5,4,3,2,1],[6,7,8,9,10,11],[0,1,7,6],[1,2,8,7],[2,3,9,8],[3,4,10,9],"
      "[4,5,11,10],[5,0,6,11]]\n";
  expect_rejected(l_shape, "objects[0].shape.convex", "declared convex but is not");
  // The same without the declaration is decomposed automatically (two boxes of 2 and 1 m^3) ...
  std::string undeclared = l_shape;
  undeclared.erase(undeclared.find("        convex: true\n"), 21);
  const Scene automatic = load_text(undeclared);
  ASSERT_EQ(automatic.objects[0].pieces.size(), 2u);
  double volume = 0;
  for (const auto& p : automatic.objects[0].pieces) {
    EXPECT_TRUE(p.is_convex());
    volume += p.volume_m3();
  }
  EXPECT_NEAR(volume, 3.0, 1e-9);
  EXPECT_FALSE(automatic.objects[0].shape.is_convex());
  // ... and loads with given pieces too.
  const Scene s = load_text(undeclared +
                            "      pieces:\n        - {type: box, size_m: [2, 1, 1], pose: {xyz_m: [1, 0.5, 0.5]}}\n"
                            "        - {type: box, size_m: [1, 1, 1], pose: {xyz_m: [0.5, 1.5, 0.5]}}\n");
  EXPECT_EQ(s.objects[0].pieces.size(), 2u);
  EXPECT_FALSE(s.objects[0].shape.is_convex());
}

// A comb of `teeth` teeth (10 mm wide, 10 mm apart) on a 10 mm spine, 10 mm thick, as a mesh
// without its pieces: one piece per tooth and one for the spine. 70 teeth need 71 pieces, more
// than the decomposition allows, and the load says so at the shape, with what to do instead.
std::string comb_object(int teeth) {
  std::vector<std::pair<int, int>> outline = {{0, 0}, {2 * teeth - 1, 0}};  // counter-clockwise
  for (int i = teeth - 1; i >= 0; --i) {
    outline.push_back({2 * i + 1, 2});
    outline.push_back({2 * i, 2});
    if (i > 0) outline.push_back({2 * i, 1}), outline.push_back({2 * i - 1, 1});
  }
  const int n = static_cast<int>(outline.size());
  std::string vertices, bottom, top, sides;
  for (int z = 0; z < 2; ++z) {
    for (const auto& [x, y] : outline) {
      vertices += (vertices.empty() ? "" : ",") + std::string("[") + std::to_string(0.01 * x) + "," +
                  std::to_string(0.01 * y) + "," + std::to_string(0.01 * z) + "]";
    }
  }
  for (int i = 0; i < n; ++i) {
    bottom += (i ? "," : "") + std::to_string(n - 1 - i);  // seen from below
    top += (i ? "," : "") + std::to_string(n + i);
    const int j = (i + 1) % n;
    sides += ",[" + std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(n + j) + "," +
             std::to_string(n + i) + "]";
  }
  return "scene:\n  objects:\n    - name: comb\n      shape:\n        type: mesh\n        vertices_m: [" +
         vertices + "]\n        faces: [[" + bottom + "],[" + top + "]" + sides + "]\n";
}

TEST(SceneLoad, AShapeTooIntricateToDecomposeIsRejectedAskingForItsPieces) {
  EXPECT_EQ(load_text(comb_object(3)).objects[0].pieces.size(), 4u);  // the same shape, 3 teeth
  expect_rejected(comb_object(70), "objects[0].shape",
                  "the shape is not convex and its automatic convex decomposition failed: "
                  "convex decomposition: needs 71 pieces, more than 64; give its convex pieces in "
                  "'pieces'");
}

TEST(SceneLoad, AnAutomaticallyDecomposedBracketStopsABlockExactlyLikeItsDeclaredPieces) {
  // The L-bracket mesh (foot 100 x 20 x 10 mm along x, upright 10 x 20 x 100 mm at x < 10 mm),
  // with and without its declared pieces; a 10 mm cube held above the foot next to the upright
  // is lowered diagonally (towards the upright too): both worlds stop it at the same fraction
  // with the same contacts.
  const std::string head = std::string("scene:\n  objects:\n    - name: bracket\n      shape: {type: mesh, file: ") +
                           TELEPROG_SOURCE_DIR + "/scenarios/examples/meshes/bracket.obj, scale: 0.001}\n";
  const std::string declared =
      head + "      pieces:\n"
             "        - {type: box, size_m: [0.1, 0.02, 0.01], pose: {xyz_m: [0.05, 0.01, 0.005]}}\n"
             "        - {type: box, size_m: [0.01, 0.02, 0.09], pose: {xyz_m: [0.005, 0.01, 0.055]}}\n";
  const std::string cube = "    - {name: cube, shape: {type: box, size_m: [0.01, 0.01, 0.01]}, "
                           "pose: {xyz_m: [0.03, 0.01, 0.04]}, movable: true}\n";
  Scene automatic = load_text(head + cube);
  ASSERT_EQ(automatic.objects[0].pieces.size(), 2u);
  Scene given = load_text(declared + cube);
  std::vector<StepResult> results;
  for (Scene* scene : {&automatic, &given}) {
    const Pose X_WE = scene->objects[1].X_WO;
    World w(*scene, WorldParams{}, X_WE);
    w.grasp("cube");
    Pose target = X_WE;
    target.translation() += Vector3(-0.03, 0, -0.04);  // cube face reaches x = 0.01 before z = 0.01
    results.push_back(w.step(target));
  }
  EXPECT_EQ(results[0].status, StepStatus::stopped_at_contact);
  EXPECT_NEAR(results[0].fraction, results[1].fraction, 1e-12);
  EXPECT_NEAR(results[0].fraction, (0.015 - 1e-4) / 0.03, 1e-9);  // the upright at x = 0.01
  ASSERT_EQ(results[0].contacts.size(), results[1].contacts.size());
  for (std::size_t i = 0; i < results[0].contacts.size(); ++i) {
    EXPECT_EQ(results[0].contacts[i].type, results[1].contacts[i].type);
  }
}

TEST(SceneLoad, PiecesThatDoNotCoverTheShapeAreRejected) {
  expect_rejected(mesh_object(kCubeFaces, "      pieces:\n        - {type: box, size_m: [0.5, 1, 1]}\n"),
                  "objects[0].pieces", "the pieces cover only");
}

TEST(SceneLoad, MissingObjFilesAndOtherFormatsAreRejected) {
  expect_rejected("scene:\n  objects:\n    - name: m\n      shape: {type: mesh, file: nowhere.obj}\n",
                  "objects[0].shape.file", "cannot open the OBJ file");
  expect_rejected("scene:\n  objects:\n    - name: m\n      shape: {type: mesh, file: part.ply}\n",
                  "objects[0].shape.file", "unsupported mesh format '.ply' (expected Wavefront .obj or STL .stl)");
  expect_rejected("scene:\n  objects:\n    - name: m\n      shape: {type: mesh, file: nowhere.stl}\n",
                  "objects[0].shape.file", "cannot open the STL file");
}

TEST(SceneLoad, AnStlFileNextToTheScenarioLoadsLikeItsObj) {
  const auto tetra = test_stl::unit_tetrahedron_triangles();
  test_stl::write_file("scene_tetra_ascii.stl", test_stl::ascii_stl(tetra));
  test_stl::write_file("scene_tetra_binary.STL", test_stl::binary_stl(tetra));
  test_stl::write_file("scene_tetra.obj", test_stl::obj_of(tetra));
  std::vector<Scene> scenes;
  for (const char* file : {"scene_tetra_ascii.stl", "scene_tetra_binary.STL", "scene_tetra.obj"}) {
    scenes.push_back(load_text(std::string("scene:\n  objects:\n    - name: t\n      shape: {type: mesh, file: ") +
                               test_stl::kDir + "/" + file + ", scale: 0.1, convex: true}\n"));
  }
  for (const Scene& s : scenes) {
    const Polyhedron& P = s.objects[0].shape;
    EXPECT_NEAR(P.volume_m3(), 0.001 / 6, 1e-15);
    EXPECT_EQ(P.vertices().size(), 4u);
    EXPECT_EQ(P.edges().size(), 6u);
    EXPECT_EQ(P.faces().size(), 4u);
    EXPECT_TRUE(P.is_convex());
  }
}

TEST(SceneLoad, ATriangulatedStlBoxHasTheFeaturesOfABox) {
  test_stl::write_file("scene_cube.stl", test_stl::binary_stl(test_stl::unit_cube_triangles()));
  const Scene s = load_text(std::string("scene:\n  objects:\n    - name: c\n      shape: {type: mesh, file: ") +
                            test_stl::kDir + "/scene_cube.stl, scale: 0.05}\n");
  const Polyhedron& P = s.objects[0].shape;
  const Polyhedron box = Polyhedron::box(Vector3(0.05, 0.05, 0.05));
  EXPECT_EQ(P.vertices().size(), box.vertices().size());
  EXPECT_EQ(P.edges().size(), box.edges().size());
  EXPECT_EQ(P.faces().size(), box.faces().size());
  EXPECT_NEAR(P.volume_m3(), box.volume_m3(), 1e-15);
  EXPECT_EQ(s.objects[0].pieces.size(), 1u);  // convex: its own piece
}

TEST(SceneLoad, BadStlFilesAreRejectedAtTheFileFieldNamingTheStlLine) {
  std::string text = test_stl::ascii_stl(test_stl::unit_tetrahedron_triangles());
  text.replace(text.find("outer loop"), 10, "outer");
  test_stl::write_file("scene_bad.stl", text);
  expect_rejected(std::string("scene:\n  objects:\n    - name: m\n      shape: {type: mesh, file: ") +
                      test_stl::kDir + "/scene_bad.stl}\n",
                  "objects[0].shape.file", "scene_bad.stl:4: expected 'loop', found 'vertex'");
  auto open = test_stl::unit_cube_triangles();
  open.pop_back();
  test_stl::write_file("scene_open.stl", test_stl::ascii_stl(open));
  expect_rejected(std::string("scene:\n  objects:\n    - name: m\n      shape: {type: mesh, file: ") +
                      test_stl::kDir + "/scene_open.stl}\n",
                  "objects[0].shape.file", "the mesh is not closed");
}

TEST(SceneLoad, AnObjFileNextToTheScenarioLoads) {
  std::ofstream(std::string(TELEPROG_BINARY_DIR) + "/scene_test_tetra.obj")
      << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const Scene s = load_text(
      "scene:\n  objects:\n    - name: t\n      shape: {type: mesh, file: scene_test_tetra.obj, "
      "scale: 0.1, convex: true}\n");
  EXPECT_NEAR(s.objects[0].shape.volume_m3(), 0.001 / 6, 1e-15);
}

TEST(SceneLoad, FlagsNamesAndKeysAreChecked) {
  const std::string box = "      shape: {type: box, size_m: [1,1,1]}\n";
  expect_rejected("scene:\n  objects:\n    - name: b\n" + box + "      fixed: true\n      movable: true\n",
                  "objects[0].fixed", "cannot be fixed and movable");
  expect_rejected("scene:\n  objects:\n    - name: b\n" + box + "    - name: b\n" + box,
                  "objects[1].name", "duplicate object name 'b'");
  expect_rejected("scene:\n  objects:\n    - name: b\n" + box + "      colour: red\n",
                  "objects[0].colour", "unknown key 'colour'");
  expect_rejected("scene:\n  objects:\n    - name: b\n      shape: {type: box, size_m: [1,0,1]}\n",
                  "objects[0].shape.size_m", "box sides must be positive");
  expect_rejected("scene:\n  objects:\n    - name: b\n" + box + "  wanted: [[b, b]]\n",
                  "wanted[0]", "two different objects");
}

}  // namespace
}  // namespace teleprog::world
