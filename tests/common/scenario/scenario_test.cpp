#include "common/scenario/scenario.h"

#include "common/config/config.h"
#include "common/geometry/rpy.h"
#include "tests/operator_station/world/stl_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace teleprog::scenario {
namespace {

const std::string kRobotDir = std::string(TELEPROG_SOURCE_DIR) + "/configs/robots";

Scenario parse(const std::string& text) {
  const auto doc = config::load_string(text, "s.yaml");
  return scenario_from_node(doc.root(), kRobotDir);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const config::Error& e) {
    return e.what();
  }
  return "no error";
}

const char* kGood = R"(robot: puma560.yaml
scene:
  objects:
    - {name: table, shape: {type: box, size_m: [0.6, 0.6, 0.05]}, pose: {xyz_m: [0.65, -0.15, 0.045]}}
    - name: block
      shape: {type: convex, vertices_m: [[0,0,0],[0.04,0,0],[0,0.04,0],[0,0,0.04]]}
      pose: {xyz_m: [0.6, -0.1, 0.07], rpy_rad: [0, 0, 0.3]}
      movable: true
      friction: 0.4
      mass_kg: 0.25
  wanted: [[block, table]]
truth:
  offsets:
    - {object: block, dxyz_m: [0.01, -0.02, 0.0], drpy_rad: [0, 0, 0.1]}
  extra_objects:
    - {name: post, shape: {type: box, size_m: [0.04, 0.04, 0.2]}, pose: {xyz_m: [0.7, 0, 0.17]}}
  absent: [table]
workcell:
  forces_N: {F_slide: 12, F_stick: 8}
  safety: {max_force_N: 50}
  wrist: {stiffness_N_per_m: [4000, 4000, 6000], sensor_pose: {xyz_m: [0, 0, 0.06]}}
  sensor: {force_noise_std_N: 0.1, seed: 7}
  rates_hz: {physics: 2000, servo: 1000, cartesian: 250}
task: {success: block_on_table}
plan: [a, b]
)";

TEST(Scenario, LoadsTheModelTheTruthAndTheWorkcellParameters) {
  const Scenario s = parse(kGood);
  EXPECT_EQ(s.robot_file, kRobotDir + "/puma560.yaml");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "table");
  EXPECT_TRUE(s.objects[0].fixed);
  EXPECT_EQ(s.objects[0].shape.type, ShapeType::kBox);
  const Object& block = s.objects[1];
  EXPECT_FALSE(block.fixed);  // movable without 'fixed' means not fixed (scene_schema)
  EXPECT_TRUE(block.movable);
  EXPECT_DOUBLE_EQ(block.friction, 0.4);
  EXPECT_DOUBLE_EQ(*block.mass_kg, 0.25);
  EXPECT_EQ(block.shape.vertices_m.size(), 4u);
  ASSERT_EQ(s.wanted.size(), 1u);
  EXPECT_EQ(s.wanted[0].first, "block");
  EXPECT_DOUBLE_EQ(s.workcell.forces.value("F_slide"), 12.0);
  EXPECT_DOUBLE_EQ(s.workcell.forces.value("F_stick"), 8.0);
  EXPECT_DOUBLE_EQ(s.workcell.forces.value("F_push"), SymbolicForces{}.F_push_N);  // default kept
  EXPECT_DOUBLE_EQ(s.workcell.safety.max_force_N, 50.0);
  EXPECT_DOUBLE_EQ(s.workcell.wrist.stiffness_N_per_m.z(), 6000.0);
  EXPECT_DOUBLE_EQ(s.workcell.wrist.X_ES.translation().z(), 0.06);
  EXPECT_EQ(s.workcell.sensor.seed, 7u);
  EXPECT_DOUBLE_EQ(s.workcell.rates.cartesian_hz, 250.0);
  ASSERT_TRUE(s.task.has_value());
  EXPECT_EQ(s.task->required<std::string>("success"), "block_on_table");
  ASSERT_TRUE(s.plan.has_value());
  EXPECT_EQ(s.plan->size(), 2u);
}

TEST(Scenario, TrueObjectsApplyTheOffsetsDropTheAbsentAndAddTheExtras) {
  const Scenario s = parse(kGood);
  const auto truth = s.true_objects();
  ASSERT_EQ(truth.size(), 2u);  // table absent, block, post
  EXPECT_EQ(truth[0].name, "block");
  EXPECT_EQ(truth[1].name, "post");
  const Object& model = s.objects[1];
  EXPECT_TRUE(truth[0].X_WO.translation().isApprox(model.X_WO.translation() + Eigen::Vector3d(0.01, -0.02, 0)));
  // Rotation offset in world axes: R_true = RPY(0, 0, 0.1) * R_model, a yaw of 0.3 + 0.1.
  EXPECT_NEAR(geometry::matrix_to_rpy(truth[0].X_WO.linear()).z(), 0.4, 1e-12);
}

TEST(Scenario, BoxVerticesAreTheCornersInTheObjectFrame) {
  Shape box;
  box.type = ShapeType::kBox;
  box.size_m = Eigen::Vector3d(0.2, 0.4, 0.6);
  box.X_OS = geometry::make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0));
  const auto v = box.vertices_in_object();
  ASSERT_EQ(v.size(), 8u);
  Eigen::Vector3d lo = v[0], hi = v[0];
  for (const auto& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(0.9, -0.2, -0.3)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(1.1, 0.2, 0.3)));
}

const char* kHead = "robot: puma560.yaml\nscene:\n  objects:\n    - {name: block, shape: {type: box, size_m: [0.1, 0.1, 0.1]}}\n";

TEST(Scenario, InjectedFaultsAreReadWithTheirKindsAndSeed) {
  const Scenario s = parse(std::string(kHead) +
                           "workcell:\n  faults: {probability: 0.01, seed: 9, kinds: [unexpected_contact]}\n");
  EXPECT_DOUBLE_EQ(s.workcell.faults.probability, 0.01);
  EXPECT_EQ(s.workcell.faults.seed, 9u);
  ASSERT_EQ(s.workcell.faults.kinds.size(), 1u);
  EXPECT_EQ(s.workcell.faults.kinds[0], FaultKind::kUnexpectedContact);
  EXPECT_DOUBLE_EQ(parse(kHead).workcell.faults.probability, 0.0) << "no injection unless asked";
}

TEST(Scenario, BadInjectedFaultsAreErrorsAtTheField) {
  const std::string head = std::string(kHead) + "workcell:\n  faults: ";
  EXPECT_EQ(error_of(head + "{probability: -0.1}\n"),
            "s.yaml:6:25: workcell.faults.probability: expected a probability in [0, 1], found -0.100000");
  EXPECT_EQ(error_of(head + "{kinds: [guard_not_met, slip]}\n"),
            "s.yaml:6:35: workcell.faults.kinds[1]: unknown fault kind 'slip' (expected guard_not_met or unexpected_contact)");
  EXPECT_EQ(error_of(head + "{kinds: []}\n"),
            "s.yaml:6:19: workcell.faults.kinds: expected a non-empty list of guard_not_met, unexpected_contact");
  EXPECT_EQ(error_of(head + "{rate: 0.1}\n"),
            "s.yaml:6:12: workcell.faults.rate: unknown key 'rate' (expected one of: probability, seed, kinds)");
}

TEST(Scenario, OffsetOfAnUnknownObjectIsAnError) {
  EXPECT_EQ(error_of(std::string(kHead) + "truth:\n  offsets:\n    - {object: blok, dxyz_m: [0, 0, 0.01]}\n"),
            "s.yaml:7:16: truth.offsets[0].object: no modelled object named 'blok'");
}

TEST(Scenario, AbsentUnknownObjectIsAnError) {
  EXPECT_EQ(error_of(std::string(kHead) + "truth:\n  absent: [table]\n"),
            "s.yaml:6:12: truth.absent[0]: no modelled object named 'table'");
}

TEST(Scenario, ExtraObjectReusingAModelNameIsAnError) {
  EXPECT_EQ(error_of(std::string(kHead) +
                     "truth:\n  extra_objects:\n    - {name: block, shape: {type: box, size_m: [1, 1, 1]}}\n"),
            "s.yaml:7:14: truth.extra_objects[0].name: duplicate object name 'block'");
}

TEST(Scenario, NonPositiveSymbolicForceIsAnError) {
  EXPECT_EQ(error_of(std::string(kHead) + "workcell:\n  forces_N: {F_slide: -3}\n"),
            "s.yaml:6:23: workcell.forces_N.F_slide: must be positive, found -3.000000");
}

TEST(Scenario, UnknownWorkcellKeyIsAnError) {
  const std::string e = error_of(std::string(kHead) + "workcell:\n  wirst: {}\n");
  EXPECT_EQ(e.substr(0, e.find("(")), "s.yaml:6:3: workcell.wirst: unknown key 'wirst' ");
}

TEST(Scenario, ServoSlowerThanFiveHundredHertzIsAnError) {
  EXPECT_EQ(error_of(std::string(kHead) + "workcell:\n  rates_hz: {servo: 250, cartesian: 100}\n"),
            "s.yaml:6:21: workcell.rates_hz.servo: the joint servo must run at >= 500 Hz (seed §10.1), found 250.000000");
}

TEST(Scenario, UnknownShapeTypeIsAnError) {
  EXPECT_EQ(error_of("robot: puma560.yaml\nscene:\n  objects:\n    - {name: b, shape: {type: sphere}}\n"),
            "s.yaml:4:31: scene.objects[0].shape.type: unknown shape type 'sphere' (expected box, convex or mesh)");
}

TEST(Scenario, MissingRobotFileIsAnError) {
  EXPECT_EQ(error_of("robot: nope.yaml\nscene:\n  objects: []\n"),
            "s.yaml:1:8: robot: cannot read robot file '" + kRobotDir + "/nope.yaml'");
}

TEST(Scenario, ANonConvexMeshWithoutPiecesIsDecomposedIntoConvexPieces) {
  // An L-shaped prism (2 x 2 x 1 minus a 1 x 1 x 1 corner), not declared convex, no pieces.
  const Scenario sc = parse(
      "robot: puma560.yaml\nscene:\n  objects:\n    - name: l\n      shape:\n        type: mesh\n"
      "        vertices_m: [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],"
      "[0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]]\n"
      "        faces: [[0,5,4,3,2,1],[6,7,8,9,10,11],[0,1,7,6],[1,2,8,7],[2,3,9,8],[3,4,10,9],"
      "[4,5,11,10],[5,0,6,11]]\n"
      "        pose: {xyz_m: [0, 0, 0.5]}\n");
  const auto parts = sc.objects[0].convex_parts();
  ASSERT_EQ(parts.size(), 2u);
  for (const auto& p : parts) {
    EXPECT_EQ(p.type, ShapeType::kConvex);
    EXPECT_TRUE(p.convex);
    EXPECT_GE(p.vertices_m.size(), 8u);  // each piece a box here
  }
  // The pieces keep the shape's pose: every corner in O lies within z in [0.5, 1.5].
  for (const auto& p : parts) {
    for (const auto& v : p.vertices_in_object()) {
      EXPECT_GE(v.z(), 0.5 - 1e-12);
      EXPECT_LE(v.z(), 1.5 + 1e-12);
    }
  }
}

TEST(Scenario, AnOpenMeshWithoutPiecesIsAnErrorNamingTheShape) {
  EXPECT_EQ(error_of("robot: puma560.yaml\nscene:\n  objects:\n    - name: m\n      shape: {type: mesh, vertices_m: [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], faces: [[0,2,1],[0,1,3],[0,3,2]]}\n"),
            "s.yaml:5:14: scene.objects[0].shape: a closed polyhedron needs at least 4 faces, got 3");
}

TEST(Scenario, AMeshWithInwardFacesIsNamedAsSuchBeforeAnyDecomposition) {
  // The cube with every face listed clockwise seen from outside: the same message as the
  // station's B-rep gives, at the shape (geometry::check_closed_mesh).
  const std::string error = error_of(
      "robot: puma560.yaml\nscene:\n  objects:\n    - name: m\n      shape: {type: mesh, vertices_m: "
      "[[0,0,0],[1,0,0],[0,1,0],[1,1,0],[0,0,1],[1,0,1],[0,1,1],[1,1,1]], faces: "
      "[[1,3,2,0],[6,7,5,4],[4,5,1,0],[3,7,6,2],[2,6,4,0],[5,7,3,1]]}\n");
  EXPECT_EQ(error.rfind("s.yaml:5:14: scene.objects[0].shape: face normals point inward", 0), 0u) << error;
}

TEST(Scenario, MeshFaceIndexOutOfRangeIsAnError) {
  EXPECT_EQ(error_of("robot: puma560.yaml\nscene:\n  objects:\n    - name: m\n      shape: {type: mesh, convex: true, vertices_m: [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], faces: [[0,2,9]]}\n"),
            "s.yaml:5:101: scene.objects[0].shape.faces[0][2]: vertex index 9 out of range [0, 4)");
}

std::string mesh_scenario(const std::string& path, const std::string& extra = "") {
  return "robot: puma560.yaml\nscene:\n  objects:\n    - name: m\n      shape: {type: mesh, convex: true, file: " +
         path + extra + "}\n";
}

TEST(Scenario, StlMeshFilesAsciiAndBinaryAreReadWithWeldedCorners) {
  const auto cube = test_stl::unit_cube_triangles();
  const std::string obj = test_stl::write_file("scenario_cube.obj", test_stl::obj_of(cube));
  const Shape from_obj = parse(mesh_scenario(obj, ", scale: 0.1")).objects[0].shape;
  for (const std::string& bytes : {test_stl::ascii_stl(cube), test_stl::binary_stl(cube)}) {
    const std::string stl = test_stl::write_file("scenario_cube.stl", bytes);
    const Shape shape = parse(mesh_scenario(stl, ", scale: 0.1")).objects[0].shape;
    EXPECT_EQ(shape.type, ShapeType::kMesh);
    EXPECT_EQ(shape.mesh_file, stl);
    EXPECT_EQ(shape.vertices_m.size(), 8u);  // 36 corners welded
    EXPECT_EQ(shape.faces.size(), 12u);      // one triangle per facet (no B-rep on this side)
    EXPECT_EQ(shape.faces, from_obj.faces);  // the OBJ lists the vertices in the same first-use order
    ASSERT_EQ(shape.vertices_m.size(), from_obj.vertices_m.size());
    for (std::size_t i = 0; i < shape.vertices_m.size(); ++i) {
      EXPECT_TRUE(shape.vertices_m[i].isApprox(from_obj.vertices_m[i], 1e-12)) << i;
    }
    double farthest_m = 0;  // the corner (1, 1, 1) scaled by 0.1
    for (const auto& v : shape.vertices_in_object()) farthest_m = std::max(farthest_m, v.norm());
    EXPECT_NEAR(farthest_m, 0.1 * std::sqrt(3.0), 1e-7);
  }
}

TEST(Scenario, BadStlMeshFilesAreErrorsAtTheFileFieldNamingTheStlFile) {
  const std::string full = test_stl::binary_stl(test_stl::unit_cube_triangles());
  const std::string cut = test_stl::write_file("scenario_cut.stl", full.substr(0, 100));
  EXPECT_EQ(error_of(mesh_scenario(cut)),
            "s.yaml:5:47: scene.objects[0].shape.file: " + cut +
                ": truncated binary STL: the header declares 12 triangles (84 + 50 x 12 = 684 bytes) but "
                "the file has 100 bytes");
  const std::string ascii = test_stl::write_file("scenario_bad.stl", "solid x\n  facet normal 0 0 1\n  endfacet\nendsolid\n");
  EXPECT_EQ(error_of(mesh_scenario(ascii)),
            "s.yaml:5:47: scene.objects[0].shape.file: " + ascii + ":3: expected 'outer', found 'endfacet'");
  EXPECT_EQ(error_of(mesh_scenario("part.ply")),
            "s.yaml:5:47: scene.objects[0].shape.file: unsupported mesh format '.ply' (expected Wavefront .obj or STL .stl)");
}

TEST(Scenario, ObjMeshFilesAreReadByTheSameReaderAsTheStationsWithTheSameMessages) {
  const std::string bad = test_stl::write_file("scenario_bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  EXPECT_EQ(error_of(mesh_scenario(bad)),
            "s.yaml:5:47: scene.objects[0].shape.file: " + bad +
                ":3: face index 9 refers to a vertex not defined yet (2 so far)");
}

}  // namespace
}  // namespace teleprog::scenario

namespace teleprog::scenario {
namespace {

TEST(ScenarioProgram, AProgramIsResolvedAgainstTheScenariosFolderAndExcludesAPlan) {
  std::string without_plan = kGood;
  const auto at = without_plan.find("plan: [a, b]\n");
  ASSERT_NE(at, std::string::npos);
  without_plan.erase(at, std::string("plan: [a, b]\n").size());
  const Scenario s = parse(without_plan + "program: touch.tp\n");
  ASSERT_TRUE(s.program.has_value());
  EXPECT_EQ(*s.program, kRobotDir + "/touch.tp");
  EXPECT_FALSE(parse(without_plan).program.has_value());
  const std::string both = error_of(std::string(kGood) + "program: touch.tp\n");
  EXPECT_NE(both.find("program: a scenario has a plan: (a live operator) or names a program:, not both"),
            std::string::npos)
      << both;
}

}  // namespace
}  // namespace teleprog::scenario
