// The kinematic virtual slave: World + PUMA 560 + gripper (seed §5.1, §5.2, §5.6).
#include "operator_station/slave/slave_scenario.h"
#include "operator_station/slave/virtual_slave.h"

#include "common/config/config.h"
#include "common/robot/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace teleprog::slave {
namespace {

using geometry::Matrix3;

std::string data(const std::string& name) {
  return std::string(TELEPROG_SOURCE_DIR) + "/tests/operator_station/slave/data/" + name;
}

std::unique_ptr<VirtualSlave> load(const std::string& name, const SlaveParams& params = {}) {
  return make_virtual_slave(load_slave_scenario(data(name)), params);
}

// The gripper pointing straight down (z_E = -z_W), fingers closing along the world y axis.
Pose down(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  X.translation() = Vector3(x, y, z);
  return X;
}

// The gripper pointing forward (z_E = +x_W), fingers closing along the world y axis.
Pose forward(double x, double y, double z) {
  Matrix3 R;
  R.col(0) = Vector3::UnitZ();
  R.col(1) = -Vector3::UnitY();
  R.col(2) = Vector3::UnitX();
  return geometry::make_pose(R, Vector3(x, y, z));
}

Pose lowered(const Pose& X, double dz) {
  Pose Y = X;
  Y.translation().z() -= dz;
  return Y;
}

// Places the slave at E = X_WE on branch rdn (elbow down: the shipped joint-3 limits of
// +-135 deg exclude the elbow-up solutions in front of the robot).
void place(VirtualSlave& s, const Pose& X_WE) {
  const auto q = s.ik(X_WE, "rdn");
  ASSERT_TRUE(q.has_value());
  const SlaveResult& r = s.set_joints(*q);
  ASSERT_FALSE(r.penetration);
}

// Block resting on the table at (0.5, -0.15), top face at z = 0.0501: the palm's front face sits
// 35 mm above E, so E at 0.0171 leaves 2 mm between palm and block (the finger tips end 35 mm
// below E, 32 mm above the block's bottom face).
constexpr double kGraspZ = 0.0171;

// FK(q) reproduces E, and every link frame in the World is FK of q: the joint vector describes
// the achieved configuration. 1e-9 m / rad: IK and FK round-off is ~1e-15, the IK tolerance 1e-9.
void expect_consistent(const VirtualSlave& s, const SlaveResult& r) {
  EXPECT_LT(geometry::translation_distance(s.fk_X_WE(r.q), r.X_WE), 1e-9);
  EXPECT_LT(geometry::rotation_angle(s.fk_X_WE(r.q), r.X_WE), 1e-9);
  EXPECT_EQ(r.q, s.q());
  const robot::FkResult fk = robot::forward_kinematics(s.model(), s.q());
  for (const auto& b : s.robot_bodies()) {
    if (b.link < 1) continue;
    const Pose X_WL = s.X_WB() * fk.X_BL[static_cast<std::size_t>(b.link - 1)];
    EXPECT_LT(geometry::translation_distance(s.world().frame_pose(b.frame), X_WL), 1e-9) << b.name;
    EXPECT_LT(geometry::rotation_angle(s.world().frame_pose(b.frame), X_WL), 1e-9) << b.name;
  }
}

// Independent check with the exact feature-pair distance (not the World's FCL/GJK path): every
// robot piece and the held object keep at least their envelope from every environment piece.
// Slack 1e-8 m: the World certifies distances to 1e-10 and allows 1e-9 below the envelope.
void expect_no_penetration(const VirtualSlave& s) {
  const world::World& w = s.world();
  const double eps = w.params().epsilon_m, eps_u = w.params().unwanted_epsilon_m;
  for (const auto& env : w.scene().objects) {
    if (env.name == s.held()) continue;
    const Pose X_WEnv = w.body_pose(w.find_body(env.name));  // where it is now
    for (const auto& b : s.robot_bodies()) {
      const double envelope = (b.link < 0 && !env.fixed) ? eps : eps_u;
      for (const auto& pa : b.pieces) {
        for (const auto& pb : env.pieces) {
          const auto d = world::exact_convex_distance(pa, w.frame_pose(b.frame), pb, X_WEnv);
          EXPECT_FALSE(d.overlapping) << b.name << " / " << env.name;
          EXPECT_GE(d.distance_m, envelope - 1e-8) << b.name << " / " << env.name;
        }
      }
    }
    if (!s.held().empty()) {
      const world::Object* held = w.scene().find(s.held());
      const Pose X_WO = w.body_pose(w.find_body(s.held()));
      for (const auto& pa : held->pieces) {
        for (const auto& pb : env.pieces) {
          const auto d = world::exact_convex_distance(pa, X_WO, pb, X_WEnv);
          EXPECT_FALSE(d.overlapping) << s.held() << " / " << env.name;
          EXPECT_GE(d.distance_m, eps - 1e-8) << s.held() << " / " << env.name;
        }
      }
    }
  }
}

std::unique_ptr<VirtualSlave> holding_block() {
  auto s = load("table_block.yaml");
  place(*s, down(0.5, -0.15, kGraspZ));
  const SlaveResult& g = s->grasp("block");
  EXPECT_EQ(g.status, SlaveStatus::ok) << g.message;
  EXPECT_EQ(s->held(), "block");
  return s;
}

TEST(VirtualSlaveFrames, EIsTheGraspFrameOnTheFlangeAndTheLinksFollowForwardKinematics) {
  auto s = load("table_block.yaml");
  // Default tool: the grasp frame, 56.25 + 25 + 35 mm out along z6 (robot/geometry.h).
  const Pose X_6G = robot::parallel_jaw_gripper(0.0).X_6G;
  EXPECT_LT(geometry::translation_distance(s->X_6E(), X_6G), 1e-15);
  EXPECT_NEAR(s->X_6E().translation().z(), 0.05625 + 0.025 + 0.035, 1e-12);
  // Initial configuration qz from the scenario.
  EXPECT_EQ(s->q(), s->model().configuration("qz"));
  expect_consistent(*s, s->last());
  EXPECT_EQ(s->world().find_body("puma.link3") >= 0, true);
  EXPECT_EQ(s->world().find_body("puma.finger_left") >= 0, true);
}

TEST(VirtualSlaveFrames, TheScenarioBasePoseMovesTheWholeArm) {
  const std::string text =
      "robot:\n  file: " + std::string(TELEPROG_SOURCE_DIR) +
      "/configs/robots/puma560.yaml\n  base_pose: {xyz_m: [1.0, 2.0, 0.5], rpy_rad: [0, 0, 0.5]}\n"
      "  initial_configuration: [0.1, -0.2, 0.3, 0.4, 0.5, 0.6]\n";
  const config::Document doc = config::load_string(text, "inline.yaml");
  const RobotSection r = parse_robot_section(doc.root()["robot"], ".");
  VirtualSlave s(world::Scene{}, r.model, r.q0);
  const Pose X_WB = geometry::make_pose_rpy(Vector3(1, 2, 0.5), Vector3(0, 0, 0.5));
  EXPECT_LT(geometry::translation_distance(s.X_WB(), X_WB), 1e-15);
  const Pose expected = X_WB * robot::flange_pose(s.model(), r.q0) * s.X_6E();
  EXPECT_LT(geometry::translation_distance(s.X_WE(), expected), 1e-12);
  EXPECT_DOUBLE_EQ(r.q0(5), 0.6);
}

TEST(VirtualSlaveScenario, RobotSectionErrorsNameTheFieldAndTheReason) {
  const std::string file = std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml";
  auto error_of = [](const std::string& text) {
    try {
      const config::Document doc = config::load_string(text, "s.yaml");
      parse_robot_section(doc.root()["robot"], ".");
    } catch (const config::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("robot:\n  file: " + file + "\n  initial_configuration: qx\n")
                .find("robot.initial_configuration: unknown configuration 'qx'"),
            std::string::npos);
  // qn of the shipped model has q3 = pi, outside the +-2.356 rad limit.
  const std::string qn = error_of("robot:\n  file: " + file + "\n  initial_configuration: qn\n");
  EXPECT_NE(qn.find("joint 3"), std::string::npos) << qn;
  EXPECT_NE(error_of("robot:\n  file: " + file + "\n  colour: red\n").find("unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of("robot:\n  file: " + file + "\n  gripper_opening_m: 0.2\n").find("outside [0"),
            std::string::npos);
  EXPECT_NE(error_of("robot: no_such_robot.yaml\n").find("cannot read robot file"), std::string::npos);
}

TEST(VirtualSlaveMonitoring, DefaultsFollowSection47) {
  auto s = load("table_block.yaml");
  auto has = [](const std::vector<world::NamePair>& l, const std::string& a, const std::string& b) {
    for (const auto& p : l) {
      if ((p.first == a && p.second == b) || (p.first == b && p.second == a)) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(s->wanted(), "block", "table"));             // held object vs environment
  EXPECT_TRUE(has(s->wanted(), "block", "wall"));
  EXPECT_TRUE(has(s->wanted(), "puma.finger_left", "block"));  // fingers may touch what they grasp
  EXPECT_TRUE(has(s->unwanted(), "puma.finger_left", "table"));
  EXPECT_TRUE(has(s->unwanted(), "puma.palm", "wall"));
  for (int i = 0; i <= 6; ++i) {
    EXPECT_TRUE(has(s->unwanted(), "puma.link" + std::to_string(i), "table")) << i;
    EXPECT_TRUE(has(s->unwanted(), "puma.link" + std::to_string(i), "block")) << i;
  }
}

TEST(VirtualSlaveStep, AMotionBeyondAJointLimitIsRefusedNamingTheJointAndFreezes) {
  auto s = load("table_block.yaml");
  place(*s, down(0.5, -0.15, 0.1));
  const Joints q0 = s->q();
  const Pose X0 = s->X_WE();
  Joints q = q0;
  q(4) = 1.8;  // joint 5 limit: +-1.745 rad
  ASSERT_LT(std::abs(q(4) - q0(4)), 0.5);  // within one step's joint motion
  const SlaveResult& r = s->step(s->fk_X_WE(q));
  EXPECT_EQ(r.status, SlaveStatus::refused_joint_limit);
  EXPECT_TRUE(r.frozen());
  ASSERT_TRUE(r.violation.has_value());
  EXPECT_EQ(r.violation->joint, 5);
  EXPECT_NE(r.message.find("joint 5"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("upper limit"), std::string::npos) << r.message;
  EXPECT_EQ(s->q(), q0);
  EXPECT_EQ(s->X_WE().matrix(), X0.matrix());
  EXPECT_EQ(r.fraction, 0.0);
}

TEST(VirtualSlaveStep, AnOutOfReachTargetIsRefusedNamingTheWorkspaceLimit) {
  auto s = load("table_block.yaml");
  place(*s, down(0.5, -0.15, 0.1));
  const Joints q0 = s->q();
  const SlaveResult& r = s->step(down(1.5, -0.15, 0.1));
  EXPECT_EQ(r.status, SlaveStatus::refused_workspace);
  EXPECT_TRUE(r.frozen());
  EXPECT_NE(r.message.find("workspace"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("beyond the reach"), std::string::npos) << r.message;
  EXPECT_EQ(s->q(), q0);
}

TEST(VirtualSlaveStep, DrivingALinkIntoTheTableRefusesFreezesAndAlertsNamingLinkAndTable) {
  auto s = load("table_edge.yaml");
  place(*s, forward(0.5, -0.15, 0.1));
  const SlaveResult* r = nullptr;
  int steps = 0;
  for (; steps < 100; ++steps) {
    r = &s->step(lowered(s->X_WE(), 0.005));
    if (r->status != SlaveStatus::ok) break;
    expect_consistent(*s, *r);
  }
  ASSERT_LT(steps, 100);
  EXPECT_EQ(r->status, SlaveStatus::refused_unwanted_collision) << r->message;
  ASSERT_TRUE(r->alert.has_value());
  const CollisionAlert& a = *r->alert;
  EXPECT_EQ(a.object_2, "table");
  EXPECT_GE(a.link, 1);
  EXPECT_LE(a.link, 6);
  EXPECT_EQ(a.object_1, "puma.link" + std::to_string(a.link));
  EXPECT_NE(a.message.find("link " + std::to_string(a.link)), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("table"), std::string::npos) << a.message;
  // Frozen: nothing moved, the same command is refused again, backing off is accepted.
  const Joints q_frozen = s->q();
  const Pose X_frozen = s->X_WE();
  const Pose again = lowered(X_frozen, 0.005);
  EXPECT_EQ(s->step(again).status, SlaveStatus::refused_unwanted_collision);
  EXPECT_EQ(s->q(), q_frozen);
  EXPECT_EQ(s->X_WE().matrix(), X_frozen.matrix());
  expect_no_penetration(*s);
  EXPECT_EQ(s->step(lowered(X_frozen, -0.005)).status, SlaveStatus::ok);
}

TEST(VirtualSlaveGrasp, TheFingersCloseOntoTheBlockAndStopAtEpsilon) {
  auto s = load("table_block.yaml");
  place(*s, down(0.5, -0.15, kGraspZ));
  EXPECT_DOUBLE_EQ(s->opening_m(), 0.06);
  const SlaveResult& g = s->grasp("block");
  ASSERT_EQ(g.status, SlaveStatus::ok) << g.message;
  EXPECT_EQ(s->held(), "block");
  // Centred block 40 mm wide: both pads stop epsilon from it, opening = 40 mm + 2 epsilon
  // (1e-7: the World's contact tolerance).
  EXPECT_NEAR(s->opening_m(), 0.04 + 2 * s->world().params().epsilon_m, 1e-7);
  expect_no_penetration(*s);
}

TEST(VirtualSlaveGrasp, GraspingAFixedObjectOrNothingIsRefusedAndTheFingersStayOpen) {
  auto s = load("table_block.yaml");
  place(*s, down(0.5, -0.15, kGraspZ));
  EXPECT_EQ(s->grasp("table").status, SlaveStatus::refused_grasp);
  EXPECT_EQ(s->grasp("nothing").status, SlaveStatus::refused_grasp);
  place(*s, down(0.4, -0.15, kGraspZ));  // 10 cm beside the block
  const SlaveResult& r = s->grasp("block");
  EXPECT_EQ(r.status, SlaveStatus::refused_grasp);
  EXPECT_NE(r.message.find("nothing between the fingers"), std::string::npos) << r.message;
  EXPECT_TRUE(s->held().empty());
  EXPECT_NEAR(s->opening_m(), 0.06, 1e-12);
}

TEST(VirtualSlaveGrasp, GraspThenMoveCarriesTheBlockRigidly) {
  auto s = holding_block();
  const world::World& w = s->world();
  const int block = w.find_body("block");
  const Pose X_EO = s->X_WE().inverse() * w.body_pose(block);
  const Vector3 p0 = w.body_pose(block).translation();
  for (int i = 0; i < 10; ++i) {
    Pose target = s->X_WE();
    target.translation() += Vector3(-0.003, 0.002, 0.005);
    const SlaveResult& r = s->step(target);
    ASSERT_EQ(r.status, SlaveStatus::ok) << r.message;
    expect_consistent(*s, r);
    // Rigid attachment: the block's pose in E is constant (1e-12: composition round-off).
    const Pose X_EO_now = s->X_WE().inverse() * w.body_pose(block);
    EXPECT_LT(geometry::translation_distance(X_EO_now, X_EO), 1e-12);
    EXPECT_LT(geometry::rotation_angle(X_EO_now, X_EO), 1e-12);
  }
  const Vector3 moved = w.body_pose(block).translation() - p0;
  EXPECT_NEAR(moved.z(), 0.05, 1e-9);
  EXPECT_NEAR(moved.x(), -0.03, 1e-9);
  // Release leaves it where it is and opens the fingers.
  const Pose X_WO = w.body_pose(block);
  s->release();
  EXPECT_TRUE(s->held().empty());
  EXPECT_LT(geometry::translation_distance(w.body_pose(block), X_WO), 1e-15);
  EXPECT_NEAR(s->opening_m(), 0.06, 1e-12);
}

TEST(VirtualSlaveContact, AHeldBlockLoweredOntoTheTableStopsAtEpsilonFaceFaceWithConsistentJoints) {
  auto s = holding_block();
  const double eps = s->world().params().epsilon_m;
  // Lift 3.05 cm, then come down in 4 mm steps: the block meets the table inside a step.
  for (int i = 0; i < 5; ++i) ASSERT_EQ(s->step(lowered(s->X_WE(), -0.0061)).status, SlaveStatus::ok);
  const SlaveResult* r = nullptr;
  int steps = 0;
  for (; steps < 20; ++steps) {
    r = &s->step(lowered(s->X_WE(), 0.004));
    if (r->status != SlaveStatus::ok) break;
  }
  ASSERT_LT(steps, 20);
  ASSERT_EQ(r->status, SlaveStatus::stopped_at_contact) << r->message;
  EXPECT_GT(r->fraction, 0.0);
  EXPECT_LT(r->fraction, 1.0);
  EXPECT_EQ(r->blocking_1, "block");
  EXPECT_EQ(r->blocking_2, "table");
  ASSERT_EQ(r->contacts.size(), 1u);
  const world::Contact& c = r->contacts[0];
  EXPECT_EQ(c.type, world::ContactType::face_face);
  EXPECT_EQ(s->world().body_name(c.f2.object), "table");
  // d = epsilon to the World's contact tolerance (1e-7 m).
  EXPECT_NEAR(c.distance_m, eps, 1e-7);
  EXPECT_NEAR(c.n_W.z(), 1.0, 1e-9);
  ASSERT_EQ(r->constraints.size(), 1u);
  EXPECT_EQ(r->constraints[0].f1, world::FeatureType::face);
  EXPECT_EQ(r->constraints[0].f2, world::FeatureType::face);
  // Eq. 10: p runs from E's origin to the contact point.
  EXPECT_LT((r->constraints[0].p_EoC_W - (c.p_W - r->X_WE.translation())).norm(), 1e-12);
  // The joints correspond to the achieved (not the commanded) pose.
  expect_consistent(*s, *r);
  expect_no_penetration(*s);
  // Pressing further: no motion into the table; sliding along it is free.
  const SlaveResult& press = s->step(lowered(s->X_WE(), 0.002));
  EXPECT_EQ(press.status, SlaveStatus::stopped_at_contact);
  EXPECT_LT(press.fraction, 1e-6);
  expect_consistent(*s, press);
  Pose slide = s->X_WE();
  slide.translation().x() += 0.003;
  EXPECT_EQ(s->step(slide).status, SlaveStatus::ok);
  expect_consistent(*s, s->last());
  expect_no_penetration(*s);
}

TEST(VirtualSlaveContact, SeededRandomSmallMotionsNeverPenetrate) {
  auto s = holding_block();
  std::mt19937 rng(20260);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int stopped = 0, refused = 0, ok = 0;
  const Vector3 centre(0.55, -0.15, 0.02);
  for (int i = 0; i < 300; ++i) {
    // Up to 2 mm and 0.6 deg per step, drifting towards the table and the wall (contacts), pulled
    // back towards the working area when E strays more than 4 cm from it.
    Vector3 t(u(rng), u(rng), u(rng));
    t *= 0.002;
    t += Vector3(0.0006, 0.0, -0.0006);
    const Vector3 off = s->X_WE().translation() - centre;
    if (off.norm() > 0.04) t -= 0.002 * off.normalized();
    const Vector3 rpy(u(rng) * 0.01, u(rng) * 0.01, u(rng) * 0.01);
    const geometry::Displacement d{s->X_WE().linear().transpose() * t, rpy};
    const SlaveResult& r = s->step(d);
    EXPECT_FALSE(r.penetration) << "step " << i;
    if (r.status == SlaveStatus::ok) ++ok;
    else if (r.status == SlaveStatus::stopped_at_contact) ++stopped;
    else ++refused;
    expect_consistent(*s, r);
    expect_no_penetration(*s);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "step " << i << ": " << to_string(r.status) << " " << r.message;
      break;
    }
  }
  // The walk exercises contact: some steps must have been cut short.
  EXPECT_GT(stopped, 10);
  EXPECT_GT(ok, 10);
  RecordProperty("refused", refused);
}

TEST(VirtualSlaveStep, NonFiniteCommandsAreRefusedWithoutMotion) {
  auto s = load("table_block.yaml");
  const Joints q0 = s->q();
  Pose X = s->X_WE();
  X.translation().x() = std::nan("");
  EXPECT_EQ(s->step(X).status, SlaveStatus::refused_invalid);
  EXPECT_EQ(s->q(), q0);
}

// ---- self-collision and the held object against the arm ----

robot::RobotModel shipped_puma() {
  return robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
}

// The elbow folded so far that the wrist comes back onto the trunk (found by a seeded search
// over the joint ranges; link 1's shoulder hub against the wrist housing).
Joints folded_onto_the_trunk() {
  Joints q;
  q << 0, -0.67, 1.46, 0, -0.26, 0;
  return q;
}

TEST(VirtualSlaveSelfCollision, ATeleportIntoSelfCollisionIsRejectedNamingBothLinksAndTheArmStays) {
  VirtualSlave s(world::Scene{}, shipped_puma(), Joints::Zero());
  try {
    s.set_joints(folded_onto_the_trunk());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link 1 (puma.link1) overlaps link 4 (puma.link4)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(s.q(), Joints::Zero());
  expect_consistent(s, s.last());
  EXPECT_THROW(VirtualSlave(world::Scene{}, shipped_puma(), folded_onto_the_trunk()), std::invalid_argument);
}

TEST(VirtualSlaveSelfCollision, FoldingTheElbowOntoTheTrunkIsRefusedBeforeTheLinksTouch) {
  Joints q = folded_onto_the_trunk();
  q(2) = 0.5;  // elbow half folded: clear
  VirtualSlave s(world::Scene{}, shipped_puma(), q);
  const SlaveResult* r = nullptr;
  int steps = 0;
  for (; steps < 100; ++steps) {  // 0.02 rad elbow steps towards the folded pose
    q(2) += 0.02;
    r = &s.step(s.fk_X_WE(q));
    if (r->frozen()) break;
    expect_consistent(s, *r);
  }
  ASSERT_NE(r, nullptr);
  ASSERT_EQ(r->status, SlaveStatus::refused_unwanted_collision) << r->message;
  ASSERT_TRUE(r->alert.has_value());
  // Both parties are the arm's own bodies, and the message names both.
  EXPECT_EQ(r->alert->object_1.rfind("puma.", 0), 0u) << r->alert->object_1;
  EXPECT_EQ(r->alert->object_2.rfind("puma.", 0), 0u) << r->alert->object_2;
  EXPECT_NE(r->message.find("would hit link"), std::string::npos) << r->message;
  EXPECT_LT(s.q()(2), folded_onto_the_trunk()(2));
  // Where the arm stopped, no self-collision pair is inside its envelope.
  EXPECT_NO_THROW(s.set_joints(s.q()));
}

TEST(VirtualSlaveSelfCollision, TheForearmHangsBesideThePedestalWithoutTouchingItAnywhereInRange) {
  // Column radius + forearm radius < shoulder offset d3 (robot/geometry.cpp): checked over 2000
  // seeded configurations within the limits.
  const robot::RobotModel m = shipped_puma();
  VirtualSlave s(world::Scene{}, m, Joints::Zero());
  const RobotBody* pedestal = nullptr;
  const RobotBody* forearm = nullptr;
  for (const auto& b : s.robot_bodies()) {
    if (b.link == 0) pedestal = &b;
    if (b.link == 3) forearm = &b;
  }
  ASSERT_TRUE(pedestal && forearm);
  std::mt19937 rng(7);
  double closest = 1e9;
  for (int k = 0; k < 2000; ++k) {
    Joints q;
    for (int j = 0; j < 6; ++j) {
      q(j) = std::uniform_real_distribution<double>(m.limits[j].lower_rad, m.limits[j].upper_rad)(rng);
    }
    const robot::FkResult fk = robot::forward_kinematics(m, q);
    const Pose X_W3 = s.X_WB() * fk.X_BL[2];
    for (const auto& pa : pedestal->pieces) {
      for (const auto& pb : forearm->pieces) {
        closest = std::min(closest, world::exact_convex_distance(pa, s.X_WB(), pb, X_W3).distance_m);
      }
    }
  }
  EXPECT_GT(closest, 0.005);
}

TEST(VirtualSlaveSelfCollision, AHeldBarCarriedIntoThePedestalIsRefusedNamingTheLinkAndTheBar) {
  // A 0.7 m bar held across the fingers (along x_W), E pointing down 0.1 m above the floor.
  world::Scene scene;
  world::Object bar;
  bar.name = "bar";
  bar.shape = world::Polyhedron::box({0.7, 0.02, 0.02});
  bar.pieces = {bar.shape};
  bar.fixed = false;
  bar.movable = true;
  bar.X_WO = down(0.6, 0, 0.1);
  scene.objects.push_back(bar);
  const robot::RobotModel m = shipped_puma();
  VirtualSlave probe(scene, m, Joints::Zero());
  const auto q0 = probe.ik(down(0.6, 0, 0.1), "rdn");
  ASSERT_TRUE(q0.has_value());
  VirtualSlave s(scene, m, *q0);
  s.attach("bar");
  // Towards the robot in 5 mm steps: the bar's near end (0.35 m from E) reaches the pedestal
  // (radius 0.085 m) when E is at x ~ 0.435.
  const SlaveResult* r = nullptr;
  double x = 0.6;
  while (x > 0.3) {
    x -= 0.005;
    r = &s.step(down(x, 0, 0.1));
    if (r->frozen()) break;
  }
  ASSERT_NE(r, nullptr);
  ASSERT_EQ(r->status, SlaveStatus::refused_unwanted_collision) << r->message;
  EXPECT_EQ(r->alert->object_1, "puma.link0");
  EXPECT_EQ(r->alert->object_2, "bar");
  EXPECT_EQ(r->alert->link, 0);
  EXPECT_NE(r->message.find("link 0 (puma.link0) would hit 'bar'"), std::string::npos) << r->message;
  EXPECT_NEAR(s.X_WE().translation().x(), 0.085 + 0.35, 0.006);
  EXPECT_FALSE(r->penetration);
}

}  // namespace
}  // namespace teleprog::slave
