// The arm behind the live session's tool: it follows every motion the session's World achieved,
// and refuses (naming the joint, the limit or both bodies) what the PUMA 560 cannot do.
#include "operator_station/session/arm_guard.h"
#include "common/robot/kinematics.h"

#include <gtest/gtest.h>

#include <string>

namespace teleprog::session {
namespace {

using geometry::Pose;
using geometry::Vector3;

robot::RobotModel puma() {
  return robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
}

// The flange pointing straight down at (x, y, z).
Pose down(double x, double y, double z) {
  return geometry::make_pose(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), Vector3(x, y, z));
}

world::Object box(const std::string& name, const Vector3& size, const Vector3& centre, bool fixed) {
  world::Object o;
  o.name = name;
  o.shape = world::Polyhedron::box(size);
  o.pieces = {o.shape};
  o.X_WO = geometry::make_pose(geometry::Matrix3::Identity(), centre);
  o.fixed = fixed;
  o.movable = !fixed;
  return o;
}

// The table of scenarios/table_slide.yaml: top face at z = 0.07.
world::Scene table_scene() {
  world::Scene s;
  s.objects.push_back(box("table", {0.6, 0.6, 0.05}, {0.65, -0.15, 0.045}, true));
  return s;
}

ArmGuard guard_at(const world::Scene& scene, const Pose& X_WE, const ArmGuardOptions& o = {}) {
  const auto q = robot::configuration_within_limits(puma(), X_WE, std::nullopt);
  EXPECT_TRUE(q.has_value());
  return ArmGuard(scene, puma(), q.value_or(robot::Joints::Zero()), o);
}

// Lowers the flange (pointing down at x, y) from z in 2 mm steps until the guard refuses or
// z_min is passed; returns the verdict and leaves z at the refused height.
master::GuardVerdict lower_until_refused(ArmGuard& g, double x, double y, double& z, double z_min) {
  master::GuardVerdict v;
  while (z > z_min && v.accepted) {
    z -= 0.002;
    v = g.follow(down(x, y, z));
  }
  return v;
}

TEST(ArmGuard, FollowsAReachableMotionWithJointsThatReproduceTheFlangePose) {
  ArmGuard g = guard_at(table_scene(), down(0.65, -0.15, 0.30));
  for (int k = 1; k <= 20; ++k) {
    const Pose X_WE = down(0.65 + 0.005 * k, -0.15, 0.30 - 0.002 * k);
    const master::GuardVerdict v = g.follow(X_WE);
    ASSERT_TRUE(v.accepted) << v.message;
    // FK of the followed joints is the commanded flange: 1e-9 m, the IK tolerance.
    const Pose X_fk = puma().X_WB * robot::flange_pose(puma(), g.q());
    EXPECT_LT(geometry::translation_distance(X_fk, X_WE), 1e-9);
    EXPECT_LT(geometry::rotation_angle(X_fk, X_WE), 1e-9);
  }
}

TEST(ArmGuard, AnOutOfReachPoseIsRefusedNamingTheWorkspaceAndTheArmStays) {
  ArmGuard g = guard_at(table_scene(), down(0.65, -0.15, 0.30));
  const robot::Joints q0 = g.q();
  const master::GuardVerdict v = g.follow(down(1.5, -0.15, 0.30));
  EXPECT_FALSE(v.accepted);
  EXPECT_FALSE(v.collision);
  EXPECT_NE(v.message.find("workspace"), std::string::npos) << v.message;
  EXPECT_EQ(g.q(), q0);
}

TEST(ArmGuard, AMotionBeyondAJointLimitIsRefusedNamingTheJoint) {
  ArmGuard g = guard_at(table_scene(), down(0.65, -0.15, 0.30));
  robot::Joints q = g.q();
  q(4) = 1.8;  // joint 5 limit: +-1.745 rad
  ASSERT_LT(std::abs(q(4) - g.q()(4)), 0.5) << "within one step's joint motion";
  const master::GuardVerdict v = g.follow(puma().X_WB * robot::flange_pose(puma(), q));
  EXPECT_FALSE(v.accepted);
  EXPECT_FALSE(v.collision);
  EXPECT_NE(v.message.find("joint 5"), std::string::npos) << v.message;
}

TEST(ArmGuard, ThePalmDrivenOntoTheTableIsRefusedNamingPalmAndTableButTheFingersAreLeftToTheTool) {
  // The fingers end 0.15125 m below the flange, the palm ~0.08 m: lowering the flange from
  // 0.30 m puts the fingers into the table top (z = 0.07) first. The guard does not check them
  // (the session's tool box carries their contacts) and refuses once the palm would touch.
  ArmGuard g = guard_at(table_scene(), down(0.65, -0.15, 0.30));
  double z = 0.30;
  const master::GuardVerdict v = lower_until_refused(g, 0.65, -0.15, z, 0.0);
  ASSERT_FALSE(v.accepted);
  EXPECT_TRUE(v.collision);
  EXPECT_EQ(v.object_1, "puma.palm");
  EXPECT_EQ(v.object_2, "table");
  EXPECT_NE(v.message.find("puma.palm would hit 'table'"), std::string::npos) << v.message;
  EXPECT_LT(z, 0.07 + 0.15125) << "the fingers were already in the table";
}

TEST(ArmGuard, ThePalmDrivenOntoAMovableBlockIsRefusedToo) {
  // The session's tool box holds the fingers only: the palm must keep clear of movable objects
  // as well (but not of the one the fingers hold). A 5 cm block on the table, the gripper open
  // over it (fingers 6 cm apart, the block between them), lowered until the palm meets it.
  world::Scene scene = table_scene();
  scene.objects.push_back(box("block", {0.05, 0.03, 0.05}, {0.65, -0.15, 0.095}, false));
  ArmGuard g = guard_at(scene, down(0.65, -0.15, 0.30));
  double z = 0.30;
  const master::GuardVerdict v = lower_until_refused(g, 0.65, -0.15, z, 0.1);
  ASSERT_FALSE(v.accepted);
  EXPECT_EQ(v.object_1, "puma.palm");
  EXPECT_EQ(v.object_2, "block") << v.message;
  EXPECT_NEAR(z, 0.12 + 0.08125, 0.003) << "the block's top at z = 0.12, the palm 81.25 mm below the flange";
  // Held, the same block does not stop the palm.
  ArmGuardOptions o;
  o.held = "block";
  ArmGuard holding = guard_at(scene, down(0.65, -0.15, 0.30), o);
  for (double zz = 0.30; zz > z - 0.01; zz -= 0.002) ASSERT_TRUE(holding.follow(down(0.65, -0.15, zz)).accepted) << zz;
}

TEST(ArmGuard, AStartInsideAnEnvelopeThrowsNamingThePair) {
  // The flange 6 cm above the table top: the palm (81.25 mm below the flange) is in the table.
  const Pose X_WE = down(0.65, -0.15, 0.07 + 0.06);
  const auto q = robot::configuration_within_limits(puma(), X_WE, std::nullopt);
  ASSERT_TRUE(q.has_value());
  try {
    ArmGuard g(table_scene(), puma(), *q, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("puma.palm and 'table'"), std::string::npos) << e.what();
  }
}

TEST(ArmGuard, TheConfigurationWithinLimitsUnwrapsTheWristNextToTheNearConfiguration) {
  // Joint 6 turned past pi (its limits are +-4.64 rad): the configuration for the same flange
  // pose keeps it there instead of wrapping it to (-pi, pi].
  const robot::RobotModel m = puma();
  const auto q0 = robot::configuration_within_limits(m, down(0.65, -0.15, 0.30), std::nullopt);
  ASSERT_TRUE(q0.has_value());
  robot::Joints near = *q0;
  near(5) += 2.5;  // the flange turned about its axis
  const Pose X_WE = m.X_WB * robot::flange_pose(m, near);
  near(5) -= 2 * 3.14159265358979323846;  // the same pose, joint 6 on the far side of -pi
  ASSERT_GT(near(5), -4.64) << "still within joint 6's limits";
  ASSERT_LT(near(5), -3.14159265358979323846);
  const auto q = robot::configuration_within_limits(m, X_WE, near);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR((*q - near).norm(), 0.0, 1e-9);
}

TEST(ArmGuard, AHeldBarCarriedIntoThePedestalIsRefusedNamingLinkZeroAndTheBar) {
  // A 0.7 m bar across the fingers along x_W, its centre at the finger pads (0.11625 m below
  // the flange); carried towards the robot, its near end (0.35 m from the flange axis) meets
  // the pedestal (radius 0.085 m).
  world::Scene scene;
  const double x0 = 0.6, z = 0.25;
  scene.objects.push_back(box("bar", {0.7, 0.02, 0.02}, {x0, 0, z - 0.11625}, false));
  ArmGuardOptions o;
  o.held = "bar";
  ArmGuard g = guard_at(scene, down(x0, 0, z), o);
  master::GuardVerdict v;
  double x = x0;
  while (x > 0.3 && v.accepted) {
    x -= 0.005;
    v = g.follow(down(x, 0, z));
  }
  ASSERT_FALSE(v.accepted);
  EXPECT_TRUE(v.collision);
  EXPECT_EQ(v.object_1, "puma.link0");
  EXPECT_EQ(v.object_2, "bar");
  EXPECT_NE(v.message.find("link 0 (puma.link0) would hit 'bar'"), std::string::npos) << v.message;
  EXPECT_NEAR(x, 0.085 + 0.35, 0.006);
}

TEST(ArmGuard, AnIgnoredObjectIsNotMonitored) {
  // A post in the wrist's way: refused when monitored, passed when ignored (an object being
  // pushed, whose pose the guard's scene does not follow).
  world::Scene scene;
  // Its top (z = 0.30) is below the wrist (the flange at 0.35) and above the palm (0.27).
  scene.objects.push_back(box("post", {0.06, 0.06, 0.3}, {0.68, -0.15, 0.15}, false));
  const double y = -0.15, z = 0.35;  // flange down at this height: reachable for 0.66 <= x <= 0.8
  ArmGuard watched = guard_at(scene, down(0.80, y, z));
  master::GuardVerdict v;
  for (double x = 0.80; x > 0.66 && v.accepted; x -= 0.005) v = watched.follow(down(x, y, z));
  EXPECT_FALSE(v.accepted);
  EXPECT_EQ(v.object_2, "post") << v.message;
  ArmGuardOptions o;
  o.ignored = {"post"};
  ArmGuard g = guard_at(scene, down(0.80, y, z), o);
  for (double x = 0.80; x > 0.66; x -= 0.005) ASSERT_TRUE(g.follow(down(x, y, z)).accepted) << x;
  o.ignored = {"nothing"};
  EXPECT_THROW(ArmGuard(scene, puma(), g.q(), o), std::invalid_argument);
}

TEST(ArmGuard, AStartInSelfCollisionOrOutsideTheLimitsThrowsNamingWhy) {
  robot::Joints q = robot::Joints::Zero();
  q(4) = 2.0;  // beyond joint 5's limit
  try {
    ArmGuard g(world::Scene{}, puma(), q, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 5"), std::string::npos) << e.what();
  }
}

TEST(ArmGuard, TheConfigurationWithinLimitsKeepsTheBranchOfTheNearConfiguration) {
  const robot::RobotModel m = puma();
  const Pose X_WE = down(0.6, -0.1, 0.25);
  const auto q_default = robot::configuration_within_limits(m, X_WE, std::nullopt);
  ASSERT_TRUE(q_default.has_value());
  const robot::IkResult all = robot::inverse_kinematics(m, m.X_WB.inverse() * X_WE);
  for (const auto& s : all.solutions) {
    if (!s.within_limits) continue;
    const auto q = robot::configuration_within_limits(m, X_WE, s.q);
    ASSERT_TRUE(q.has_value());
    EXPECT_EQ(robot::branch_of(m, *q), s.branch);
  }
  EXPECT_FALSE(robot::configuration_within_limits(m, down(1.5, 0, 0.3), std::nullopt).has_value());
}

}  // namespace
}  // namespace teleprog::session
