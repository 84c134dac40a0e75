// Contact type determination (§5.5), constraint normals (§6.3.2) and Eq. 10 constraints for every
// contact type of the seed's Figure 6, on hand-built cases: the movable object (MO) is lowered
// onto the environment by one commanded step that the world stops at d = epsilon.
#include "operator_station/world/world.h"
#include "test_shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace teleprog::world {
namespace {

using test::make;

constexpr double kPi = 3.14159265358979323846;
// Normals and directions are built from exact unit vectors and rotations: 1e-9 covers rounding
// and the 1e-9 m stopping tolerance over 0.1 m features.
constexpr double kVecTol = 1e-9;

struct Case {
  WorldParams params;
  World* world = nullptr;
};

// MO starts at X_WM (E at MO's origin) and is commanded down by `drop` metres (or along `dir`).
const StepResult& lower(World& w, const Vector3& motion) {
  return w.step(geometry::make_pose(w.X_WE().linear(), w.X_WE().translation() + motion));
}

World make_world(std::vector<Object> env, Object mo, const WorldParams& params = {}) {
  Scene scene;
  mo.fixed = false;
  mo.movable = true;
  const Pose X_WE = mo.X_WO;
  const std::string name = mo.name;
  scene.objects = std::move(env);
  scene.objects.push_back(std::move(mo));
  World w(std::move(scene), params, X_WE);
  w.grasp(name);
  return w;
}

const Polyhedron kBox = Polyhedron::box({0.1, 0.1, 0.1});
const Object kTable = test::object("table", Polyhedron::box({1, 1, 0.1}), make({0, 0, -0.05}));

TEST(ContactTypes, BoxFaceDownOnTableIsFaceFaceWithTheTableNormal) {
  World w = make_world({kTable}, test::object("mo", kBox, make({0.1, 0.2, 0.1}), false));
  const StepResult& r = lower(w, {0, 0, -0.1});
  ASSERT_EQ(r.status, StepStatus::stopped_at_contact);
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::face_face);
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));
  // Contact point: centroid of the overlap of the two faces = the block's bottom face centre.
  EXPECT_TRUE(c.p_W.isApprox(Vector3(0.1, 0.2, w.params().epsilon_m), 1e-9)) << c.p_W.transpose();
  // Eq. 10: p runs from the wrist centre (E's origin = block centre) to the contact point.
  ASSERT_EQ(r.constraints.size(), 1u);
  EXPECT_TRUE(r.constraints[0].p_EoC_W.isApprox(Vector3(0, 0, -0.05), 1e-9));
  EXPECT_EQ(r.constraints[0].f1, FeatureType::face);
  EXPECT_EQ(r.constraints[0].f2, FeatureType::face);
  EXPECT_EQ(r.constraints[0].e_W, Vector3::Zero());
}

// The contact polygon of a face/face contact is the overlap of the two faces, clipped in the
// environment face's plane; its centroid is the contact point.

// MO lowered 0.1 m onto the environment: the one contact it stops at (a default Contact, after a
// failed expectation, when there is not exactly one).
Contact lowered_onto_a_face(World& w) {
  const StepResult& r = lower(w, {0, 0, -0.1});
  EXPECT_EQ(r.contacts.size(), 1u);
  return r.contacts.size() == 1u ? r.contacts[0] : Contact{};
}

TEST(ContactPolygon, ABlockOverhangingTheTableEdgeTouchesOverTheSupportedPartOnly) {
  // Block x in [0.43, 0.53], table top x <= 0.5: overlap x in [0.43, 0.5], centroid x = 0.465.
  World w = make_world({kTable}, test::object("mo", kBox, make({0.48, 0.2, 0.1}), false));
  const Contact c = lowered_onto_a_face(w);
  ASSERT_EQ(c.type, ContactType::face_face);
  EXPECT_TRUE(c.p_W.isApprox(Vector3(0.465, 0.2, w.params().epsilon_m), 1e-9)) << c.p_W.transpose();
  ASSERT_EQ(c.patch_W.size, 4);
  for (int i = 0; i < c.patch_W.size; ++i) {
    const Vector3& q = c.patch_W.corners[static_cast<std::size_t>(i)];
    EXPECT_TRUE(std::abs(q.x() - 0.43) < 1e-9 || std::abs(q.x() - 0.5) < 1e-9) << q.transpose();
    EXPECT_NEAR(std::abs(q.y() - 0.2), 0.05, 1e-9) << q.transpose();
  }
}

TEST(ContactPolygon, APlateOnAPostTouchesOverThePostsTopFace) {
  // The post's 4 cm top face lies wholly under the 30 cm plate: the overlap is the post's face.
  const Object post = test::object("post", Polyhedron::box({0.04, 0.04, 0.2}), make({0.2, 0, 0.1}));
  World w = make_world({post}, test::object("mo", Polyhedron::box({0.3, 0.3, 0.02}), make({0.21, 0.01, 0.3}), false));
  const Contact c = lowered_onto_a_face(w);
  ASSERT_EQ(c.type, ContactType::face_face);
  EXPECT_TRUE(c.p_W.isApprox(Vector3(0.2, 0, 0.2 + w.params().epsilon_m), 1e-9)) << c.p_W.transpose();
  ASSERT_EQ(c.patch_W.size, 4);
  for (int i = 0; i < c.patch_W.size; ++i) {
    const Vector3& q = c.patch_W.corners[static_cast<std::size_t>(i)];
    EXPECT_NEAR(std::abs(q.x() - 0.2), 0.02, 1e-9) << q.transpose();
    EXPECT_NEAR(std::abs(q.y()), 0.02, 1e-9) << q.transpose();
  }
}

TEST(ContactPolygon, ABlockTurnedFortyFiveDegreesOnAnEqualPostTouchesOverARegularOctagon) {
  const Object post = test::object("post", Polyhedron::box({0.1, 0.1, 0.2}), make({0, 0, 0.1}));
  World w = make_world({post}, test::object("mo", kBox, make({0, 0, 0.3}, {0, 0, kPi / 4}), false));
  const Contact c = lowered_onto_a_face(w);
  ASSERT_EQ(c.type, ContactType::face_face);
  EXPECT_TRUE(c.p_W.isApprox(Vector3(0, 0, 0.2 + w.params().epsilon_m), 1e-9)) << c.p_W.transpose();
  ASSERT_EQ(c.patch_W.size, 8);
  // Every corner lies on both squares' boundaries: |x| or |y| = 0.05 and |x'| or |y'| = 0.05
  // in the block's frame turned by 45 degrees; all at radius 0.05 / cos(22.5 deg).
  const double r_corner = 0.05 / std::cos(kPi / 8);
  for (int i = 0; i < c.patch_W.size; ++i) {
    const Vector3& q = c.patch_W.corners[static_cast<std::size_t>(i)];
    EXPECT_NEAR(std::hypot(q.x(), q.y()), r_corner, 1e-9) << q.transpose();
    EXPECT_LE(std::max(std::abs(q.x()), std::abs(q.y())), 0.05 + 1e-9) << q.transpose();
  }
}

TEST(ContactTypes, BoxCornerDownIsVertexFaceAtTheVertex) {
  const Pose X = make({0, 0, 0.2}, {kPi / 4, std::atan(1 / std::sqrt(2.0)), 0});
  World w = make_world({kTable}, test::object("mo", kBox, X, false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::vertex_face);
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));  // higher order: the table face
  EXPECT_NEAR(c.p_W.z(), w.params().epsilon_m, 1e-9);       // the vertex itself
  EXPECT_EQ(c.e_W, Vector3::Zero());
}

TEST(ContactTypes, BoxEdgeDownIsEdgeFaceWithTheEdgeDirection) {
  World w = make_world({kTable}, test::object("mo", kBox, make({0, 0, 0.2}, {kPi / 4, 0, 0}), false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::edge_face);
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));
  EXPECT_NEAR(std::abs(c.e_W.x()), 1.0, kVecTol);  // the box edge along x
  EXPECT_TRUE(c.p_W.isApprox(Vector3(0, 0, w.params().epsilon_m), 1e-9));  // edge midpoint
}

TEST(ContactTypes, FaceDownOnAnUpwardEdgeIsFaceEdgeWithMOsFaceNormalNegated) {
  const Object ridge = test::object("ridge", kBox, make({0, 0, 0}, {0, kPi / 4, 0}));
  World w = make_world({ridge}, test::object("mo", kBox, make({0.01, 0.02, 0.2}), false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::face_edge);
  // The higher-order feature is MO's bottom face (normal -z): the constraint normal is +z.
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));
  EXPECT_NEAR(std::abs(c.e_W.y()), 1.0, kVecTol);  // the ridge edge along y
}

TEST(ContactTypes, FaceDownOnAnUpwardCornerIsFaceVertex) {
  const Object spike = test::object("spike", kBox, make({0, 0, 0}, {kPi / 4, std::atan(1 / std::sqrt(2.0)), 0}));
  World w = make_world({spike}, test::object("mo", kBox, make({0.01, 0.02, 0.2}), false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::face_vertex);
  EXPECT_TRUE(r.contacts[0].n_W.isApprox(Vector3::UnitZ(), kVecTol));
}

TEST(ContactTypes, CrossedEdgesAreEdgeEdgeWithTheCrossProductNormal) {
  const Object ridge = test::object("ridge", kBox, make({0, 0, 0}, {0, kPi / 4, 0}));  // edge along y
  World w = make_world({ridge}, test::object("mo", kBox, make({0, 0, 0.3}, {kPi / 4, 0, 0}), false));
  const StepResult& r = lower(w, {0, 0, -0.3});  // MO edge along x
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::edge_edge_crossing);
  // §6.3.2 exception: n = e1 x e2 (x cross y = z), directed towards MO (up).
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));
}

TEST(ContactTypes, ParallelEdgesAreAnEdgeEdgeLineContactWithTheEnvironmentEdgeNormal) {
  const Object ridge = test::object("ridge", kBox, make({0, 0, 0}, {0, kPi / 4, 0}));  // along y
  World w = make_world({ridge}, test::object("mo", kBox, make({0, 0.03, 0.3}, {0, kPi / 4, 0}), false));
  const StepResult& r = lower(w, {0, 0, -0.3});
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::edge_edge_parallel);
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));  // bisector of the ridge's faces
  EXPECT_NEAR(std::abs(c.e_W.y()), 1.0, kVecTol);
  // Contact point: middle of the overlap of the two edges (y from -0.02 to 0.05 -> 0.015).
  EXPECT_NEAR(c.p_W.y(), 0.015, 1e-9);
}

TEST(ContactTypes, CornerOnAnEdgeIsVertexEdge) {
  const Object ridge = test::object("ridge", kBox, make({0, 0, 0}, {0, kPi / 4, 0}));
  const Pose X = make({0, 0.01, 0.3}, {kPi / 4, std::atan(1 / std::sqrt(2.0)), 0.3});
  World w = make_world({ridge}, test::object("mo", kBox, X, false));
  const StepResult& r = lower(w, {0, 0, -0.3});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::vertex_edge);
  EXPECT_TRUE(r.contacts[0].n_W.isApprox(Vector3::UnitZ(), kVecTol));  // the edge's normal
  EXPECT_NEAR(std::abs(r.contacts[0].e_W.y()), 1.0, kVecTol);
}

TEST(ContactTypes, EdgeOnAnUpwardCornerIsEdgeVertex) {
  const Object spike = test::object("spike", kBox, make({0, 0, 0}, {kPi / 4, std::atan(1 / std::sqrt(2.0)), 0}));
  // The MO edge (along y) passes right above the spike's apex.
  World w = make_world({spike}, test::object("mo", kBox, make({0, 0.01, 0.3}, {0, kPi / 4, 0}), false));
  const StepResult& r = lower(w, {0, 0, -0.3});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::edge_vertex);
  EXPECT_TRUE(r.contacts[0].n_W.isApprox(Vector3::UnitZ(), kVecTol));  // MO edge normal, negated
}

TEST(ContactTypes, CornerOnCornerIsVertexVertexWithTheEnvironmentVertexNormal) {
  const Pose up = make({0, 0, 0}, {kPi / 4, std::atan(1 / std::sqrt(2.0)), 0});
  const Object spike = test::object("spike", kBox, up);
  // Same orientation (one corner straight down), turned about the vertical by 0.3 rad.
  Pose down = up;
  down.linear() = Eigen::AngleAxisd(0.3, Vector3::UnitZ()).toRotationMatrix() * up.linear();
  down.translation() = Vector3(0, 0, 0.3);
  World w = make_world({spike}, test::object("mo", kBox, down, false));
  const StepResult& r = lower(w, {0, 0, -0.3});
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  ASSERT_EQ(c.type, ContactType::vertex_vertex);
  const Polyhedron& spike_shape = w.body_shape(c.f2.object);
  const Vector3 expected = up.linear() * spike_shape.vertex_normal(c.f2.index);
  EXPECT_TRUE(c.n_W.isApprox(expected, kVecTol));
  EXPECT_GT(c.n_W.z(), 0.99);  // the spike's top corner normal points up
}

TEST(ContactTypes, PyramidTipInAVGrooveIsVertexOnAConcaveEdge) {
  const Object groove = test::groove_object("groove", 0.2, make({0, 0, 0}));
  const Polyhedron tip = test::pyramid(Vector3::UnitZ(), 0.1, 0.01);
  World w = make_world({groove}, test::object("mo", tip, make({0, 0.01, 0.2}), false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u) << describe(r.contacts[0].f1, r.contacts[0].f2);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::vertex_edge);
  EXPECT_EQ(c.f2.convexity, Convexity::concave);
  EXPECT_EQ(describe(c.f1, c.f2), "vertex/concave-edge");
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));  // bisector of the groove faces
  EXPECT_NEAR(std::abs(c.e_W.y()), 1.0, kVecTol);
}

TEST(ContactTypes, WedgeEdgeInAVGrooveIsAnEdgeOnConcaveEdgeLineContact) {
  const Object groove = test::groove_object("groove", 0.2, make({0, 0, 0}));
  World w = make_world({groove}, test::object("mo", test::wedge(0.1, 0.01, 0.03), make({0, 0, 0.2}), false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::edge_edge_parallel);
  EXPECT_EQ(describe(c.f1, c.f2), "edge/concave-edge");
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));
}

TEST(ContactTypes, PyramidTipInAnInsideCornerIsVertexOnAConcaveVertex) {
  const double s = 0.1;
  const Object corner = test::notched_object("corner", s, make({0, 0, 0}));
  const Vector3 d = Vector3(1, 1, 1).normalized();
  const Polyhedron tip = test::pyramid(d, 0.1, 0.005);
  const Vector3 start = Vector3(s, s, s) + d * 0.05;
  World w = make_world({corner}, test::object("mo", tip, make(start), false));
  const StepResult& r = lower(w, -d * 0.05);
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::vertex_vertex);
  EXPECT_EQ(describe(c.f1, c.f2), "vertex/concave-vertex");
  EXPECT_TRUE(c.n_W.isApprox(d, kVecTol));  // the concave vertex's normal, out of the corner
}

TEST(ContactTypes, VGrooveOfMOOnAnEnvironmentRidgeIsConcaveEdgeOnEdge) {
  // MO carries the concave feature: an upside-down groove block lowered onto a wedge ridge.
  Object mo = test::groove_object("mo", 0.2, make({0, 0, 0.3}, {kPi, 0, 0}));
  const Object ridge = test::object("ridge", test::wedge(0.1, 0.01, 0.03), make({0, 0, 0}, {kPi, 0, 0}));
  World w = make_world({ridge}, mo);
  const StepResult& r = lower(w, {0, 0, -0.3});
  ASSERT_EQ(r.contacts.size(), 1u);
  const Contact& c = r.contacts[0];
  EXPECT_EQ(c.type, ContactType::edge_edge_parallel);
  EXPECT_EQ(describe(c.f1, c.f2), "concave-edge/edge");
  // Tie between edges: the environment edge (the ridge) determines the normal: its bisector, up.
  EXPECT_TRUE(c.n_W.isApprox(Vector3::UnitZ(), kVecTol));
}

TEST(ContactUpgrade, ANearlyFlatFaceIsUpgradedToFaceFaceAndRealigned) {
  // Tilted 3 mrad about x and 2 mrad about y: the distance estimator sees a vertex, the
  // tolerance (10 mrad) upgrades it to face/face and realignment levels the block.
  World w = make_world({kTable}, test::object("mo", kBox, make({0, 0, 0.2}, {0.003, 0.002, 0}), false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::face_face);
  EXPECT_TRUE(r.realigned);
  const Vector3 bottom = w.X_WE().linear() * Vector3(0, 0, -1);
  EXPECT_NEAR(bottom.z(), -1.0, 1e-12);
  // All four bottom corners now sit at epsilon, none below.
  for (int i = 0; i < 4; ++i) {
    const Vector3 corner = w.X_WE() * Vector3((i & 1) ? 0.05 : -0.05, (i & 2) ? 0.05 : -0.05, -0.05);
    EXPECT_NEAR(corner.z(), w.params().epsilon_m, 1e-9);
  }
}

TEST(ContactUpgrade, ATiltBeyondTheToleranceStaysAnEdgeContact) {
  WorldParams p;
  p.realign = false;
  World w = make_world({kTable}, test::object("mo", kBox, make({0, 0, 0.2}, {0.05, 0, 0}), false), p);
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::edge_face);
  EXPECT_FALSE(r.realigned);
}

TEST(ContactUpgrade, ASlightlySkewEdgeIsUpgradedFromVertexToEdgeFace) {
  // 45 deg about x (edge down) plus a 4 mrad roll of that edge: a vertex/face for the distance
  // estimator, an edge/face after the upgrade, and the edge is levelled.
  World w = make_world({kTable}, test::object("mo", kBox, make({0, 0, 0.2}, {kPi / 4, 0.004, 0}), false));
  const StepResult& r = lower(w, {0, 0, -0.2});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].type, ContactType::edge_face);
  EXPECT_TRUE(r.realigned);
  EXPECT_NEAR(r.contacts[0].e_W.z(), 0.0, 1e-12);
}

TEST(SupportFeature, ClimbingFromAStartVertexFindsTheSameFeatureAsScanningEveryVertex) {
  // A 300-point hull (seeded) and a box (exact ties on its faces and edges), seeded directions
  // plus the box's face and edge directions; the climb starts from the previous answer.
  std::mt19937 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vector3> points;
  for (int k = 0; k < 300; ++k) points.push_back(0.04 * Vector3(g(rng), g(rng), g(rng)).normalized());
  const Polyhedron round = Polyhedron::convex_hull(points, false);
  const Polyhedron box = Polyhedron::box({0.1, 0.06, 0.04});
  std::vector<Vector3> dirs = {Vector3::UnitX(), -Vector3::UnitZ(), Vector3(1, 1, 0).normalized(),
                               Vector3(0, -1, 1).normalized()};
  for (int k = 0; k < 200; ++k) dirs.push_back(Vector3(g(rng), g(rng), g(rng)).normalized());
  const Pose X = make({0.1, -0.2, 0.3}, {0.3, -0.2, 0.5});
  for (const Polyhedron* P : {&round, &box}) {
    int start = 0;
    for (const Vector3& u : dirs) {
      double mis_scan = 0, mis_climb = 0;
      const Feature scan = support_feature(*P, X, u, ContactTolerances{}, &mis_scan);
      const Feature climb = support_feature(*P, X, u, ContactTolerances{}, &mis_climb, &start);
      EXPECT_EQ(scan.type, climb.type);
      EXPECT_EQ(scan.index, climb.index);
      EXPECT_EQ(mis_scan, mis_climb);
    }
  }
}

}  // namespace
}  // namespace teleprog::world
