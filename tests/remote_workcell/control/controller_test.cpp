#include "remote_workcell/control/hybrid_controller.h"

#include "common/config/config.h"
#include "common/scenario/scenario.h"
#include "tests/remote_workcell/rig.h"

#include <gtest/gtest.h>

namespace teleprog::workcell_test {
namespace {

using control::Primitive;
using control::PrimitiveKind;
using control::Termination;

Pose world_axes_at(const Vector3& p) { return geometry::make_pose(Eigen::Matrix3d::Identity(), p); }

TEST(JointServo, StepResponseSettlesWithoutSteadyStateError) {
  Rig rig;
  const Joints q0 = ik(rig.model, down_at(work_point(0.1)));
  rig.build({}, q0);
  const Joints step = (Joints() << 0.02, -0.02, 0.03, 0.05, -0.05, 0.05).finished();
  const Joints q_cmd = q0 + step;
  const control::ServoGains gains;
  double worst_late = 0, worst_overshoot = 0;
  while (rig.sim->time_s() < 1.0) {
    const auto r = control::servo_step(rig.sim->dynamic_model(), gains, rig.sim->q(), rig.sim->qd(), q_cmd, Joints::Zero());
    rig.sim->set_joint_torques(r.tau);
    rig.sim->step();
    const Joints e = q_cmd - rig.sim->q();
    for (int i = 0; i < 6; ++i) {
      worst_overshoot = std::max(worst_overshoot, -e(i) / step(i));  // beyond the target
      if (rig.sim->time_s() > 0.3) worst_late = std::max(worst_late, std::abs(e(i) / step(i)));
    }
  }
  // Critically damped at 60 rad/s per joint: settled to 5 % within 0.3 s (5 time constants plus
  // the coupling between joints), overshoot below 10 % (coupling and the wrist's tool dynamics),
  // and no steady-state error (exact gravity feed-forward): below 1e-4 rad after 1 s.
  EXPECT_LT(worst_late, 0.05);
  EXPECT_LT(worst_overshoot, 0.10);
  EXPECT_LT((q_cmd - rig.sim->q()).cwiseAbs().maxCoeff(), 1e-4);
}

// Guarded approach onto the table (§8.1): Move down with GuardForce on z.
struct Approach {
  double z_contact = 0;  // flange z at first tool-table contact
  double z_final = 0;
  Vector6 final_F;
  Termination termination = Termination::kNone;
  std::string message;
};

Approach guarded_approach(Rig& rig, double force_N, double duration_s) {
  Approach a;
  Primitive p;
  p.kind = PrimitiveKind::kMove;
  p.X_WT = world_axes_at(rig.sim->X_WE().translation());
  p.displacement_T << 0, 0, -0.06, 0, 0, 0;
  p.duration_s = duration_s;
  p.guards.force << 0, 0, force_N, 0, 0, 0;
  EXPECT_EQ(rig.ctl->start(p, rig.input()), "");
  bool touched = false;
  rig.run(10.0, [&] {
    if (!touched && rig.touching("table")) {
      touched = true;
      a.z_contact = rig.sim->X_WE().translation().z();
    }
  });
  a.termination = rig.ctl->report().termination;
  a.message = rig.ctl->report().message;
  rig.settle(0.5);
  a.z_final = rig.sim->X_WE().translation().z();
  a.final_F = rig.ctl->wrench_T();
  EXPECT_TRUE(touched);
  return a;
}

TEST(HybridController, GuardedMoveStopsWithinTwoMillimetresOfFirstContact) {
  Rig rig;
  rig.build({table()}, ik(rig.model, down_at(work_point())));
  const double F_contact = 5.0;
  const Approach a = guarded_approach(rig, F_contact, 2.0);
  ASSERT_EQ(a.termination, Termination::kGuard) << a.message;
  EXPECT_EQ(rig.ctl->report().guard_axis, 2);
  EXPECT_LT(std::abs(a.z_final - a.z_contact), 0.002);
  // The guard fired on |f_z| >= F_contact; after stopping, the held contact force stays near it
  // (the command stops where the filtered force crossed the guard; the arm's lag adds a little).
  EXPECT_LT(a.final_F(2), -0.5 * F_contact);
  EXPECT_GT(a.final_F(2), -2.0 * F_contact);
  EXPECT_LT(std::abs(rig.ctl->report().peak_F_T(2)), 3.0 * F_contact);
}

TEST(HybridController, ForceControlledSlideKeepsTheNormalForceWithinTwentyPercent) {
  Rig rig;
  rig.build({table()}, ik(rig.model, down_at(work_point())));
  ASSERT_EQ(guarded_approach(rig, 5.0, 2.0).termination, Termination::kGuard);
  const double F_slide = 10.0;
  Primitive slide;
  slide.kind = PrimitiveKind::kSlide;
  slide.X_WT = world_axes_at(rig.sim->X_WE().translation());
  slide.selection = control::Selection::from_string("PPFPPP");
  slide.preload_T << 0, 0, -F_slide, 0, 0, 0;
  slide.displacement_T << -0.10, 0, 0, 0, 0, 0;
  ASSERT_EQ(rig.ctl->start(slide, rig.input()), "");
  const double t0 = rig.sim->time_s();
  const double x0 = rig.sim->X_WE().translation().x();
  double lo = 1e9, hi = -1e9;
  rig.run(10.0, [&] {
    if (rig.sim->time_s() - t0 < 0.4) return;  // the preload ramps up from the approach's 5 N
    const Vector3 f_W = rig.sim->X_WS().linear() * rig.sim->wrench_S_true().head<3>();
    lo = std::min(lo, -f_W.z());
    hi = std::max(hi, -f_W.z());
  });
  ASSERT_EQ(rig.ctl->report().termination, Termination::kCompleted) << rig.ctl->report().message;
  EXPECT_GT(lo, 0.8 * F_slide);
  EXPECT_LT(hi, 1.2 * F_slide);
  // The commanded 10 cm were travelled (the arm lags a fraction of a millimetre under friction).
  EXPECT_NEAR(rig.sim->X_WE().translation().x() - x0, -0.10, 0.002);
}

TEST(HybridController, PlaneSlideTakesMomentsAboutTheTravellingContactPointAndKeepsTheBlockFlat) {
  // A face/face slide of a held block on the table (§8.3): z and the tilts rx, ry
  // force-controlled at zero torque, the task frame at the contact point when the slide starts.
  // The moments must be taken about the point that travels with the hand: about the fixed start
  // point the normal force has a lever that grows with the slide, and zero-torque control tilts
  // the hand to cancel it (0.044 rad after 9 cm in the corner_slide scenario before the mend).
  Rig rig;
  rig.options.initial_opening_m = 0.07;
  const double flange_z = kTableTop + 0.01 + tip_offset(rig.options);  // fingertips 1 cm up
  const Vector3 p_block(0.60, -0.15, kTableTop + 0.02);
  const auto block = box("block", Vector3(0.03, 0.04, 0.04), world_axes_at(p_block), false, 0.2);
  rig.build({table(), block}, ik(rig.model, down_at(Vector3(p_block.x(), p_block.y(), flange_z))));
  Primitive grasp;
  grasp.kind = PrimitiveKind::kGrasp;
  ASSERT_EQ(rig.ctl->start(grasp, rig.input()), "");
  rig.run(3.0);
  ASSERT_EQ(rig.sim->gripper().grasped, "block") << rig.ctl->report().message;
  const Pose X_WE0 = rig.sim->X_WE();
  Primitive slide;
  slide.kind = PrimitiveKind::kSlide;
  slide.X_WT = world_axes_at(Vector3(p_block.x(), p_block.y(), kTableTop));
  slide.selection = control::Selection::from_string("PPFFFP");
  slide.preload_T << 0, 0, -10.0, 0, 0, 0;
  slide.displacement_T << 0.09, 0, 0, 0, 0, 0;
  ASSERT_EQ(rig.ctl->start(slide, rig.input()), "");
  double worst_tilt = 0;
  rig.run(10.0, [&] {
    worst_tilt = std::max(worst_tilt, geometry::rotation_angle(world_axes_at(p_block), rig.sim->object("block")->X_WO));
  });
  ASSERT_EQ(rig.ctl->report().termination, Termination::kCompleted) << rig.ctl->report().message;
  EXPECT_NEAR(rig.sim->X_WE().translation().x() - X_WE0.translation().x(), 0.09, 0.003);
  // Friction (0.5 x 10 N at the block's bottom) and the grasp's give leave a few mrad; 0.01 rad
  // is a quarter of what the fixed moment point gave.
  EXPECT_LT(worst_tilt, 0.01);
}

TEST(HybridController, APayloadsWeightIsCompensatedAtEveryOrientation) {
  // A 0.4 kg block held 0.15 m out along the flange axis: its weight reads about 3.9 N and, once
  // tilted, a moment at the sensor. A fixed tare is right only where it was taken; the payload
  // model removes the weight at any orientation.
  const double mass = 0.4;
  for (const double tilt : {0.0, -0.3}) {
    Rig rig;
    const Pose X_WE0 = geometry::make_pose(
        Eigen::AngleAxisd(tilt, Vector3::UnitY()).toRotationMatrix() * down_at(work_point(0.1)).linear(),
        work_point(0.1));
    const Pose X_WO = geometry::make_pose(X_WE0.linear(), X_WE0 * Vector3(0, 0, 0.15));
    rig.build({box("block", Vector3(0.04, 0.04, 0.04), X_WO, false, mass)}, ik(rig.model, X_WE0));
    ASSERT_TRUE(rig.sim->attach("block"));
    rig.settle(0.5);
    const Vector6 raw = rig.ctl->wrench_T();
    EXPECT_NEAR(raw.head<3>().norm(), mass * 9.81, 0.3) << "tilt " << tilt << ": the weight is read";
    rig.ctl->set_payload(mass, rig.sim->X_WS().inverse() * rig.sim->object("block")->X_WO.translation());
    rig.settle(0.2);
    // What is left is the sensor's noise and the servo's residual motion: 0.15 N, 0.02 N m.
    EXPECT_LT(rig.ctl->wrench_T().head<3>().norm(), 0.15) << "tilt " << tilt;
    EXPECT_LT(rig.ctl->wrench_T().tail<3>().norm(), 0.02) << "tilt " << tilt;
  }
  Rig rig;
  rig.build({}, ik(rig.model, down_at(work_point())));
  EXPECT_THROW(rig.ctl->set_payload(-1.0, Vector3::Zero()), std::invalid_argument);
}

scenario::Scenario moved_block_scenario() {
  const std::string text = R"(
robot: puma560.yaml
scene:
  objects:
    - {name: table, shape: {type: box, size_m: [0.6, 0.6, 0.05]}, pose: {xyz_m: [0.65, -0.15, 0.045]}}
    - name: block
      shape: {type: box, size_m: [0.05, 0.05, 0.04]}
      pose: {xyz_m: [0.65, -0.15, 0.09]}
      movable: true
      mass_kg: 0.3
truth:
  offsets:
    - {object: block, dxyz_m: [0.10, 0.0, 0.0]}
  extra_objects:
    - {name: post, shape: {type: box, size_m: [0.04, 0.04, 0.15]}, pose: {xyz_m: [0.65, -0.03, 0.145]}}
    - {name: pillar, shape: {type: box, size_m: [0.04, 0.04, 0.5]}, pose: {xyz_m: [0.45, -0.35, 0.32]}}
)";
  const auto doc = config::load_string(text, "moved_block.yaml");
  return scenario::scenario_from_node(doc.root(), std::string(TELEPROG_SOURCE_DIR) + "/configs/robots");
}

std::vector<sim::SimObject> truth_objects(const scenario::Scenario& s) {
  std::vector<sim::SimObject> out;
  for (const auto& o : s.true_objects()) out.push_back(sim::sim_object(o));
  return out;
}

TEST(HybridController, GuardedMoveThatMissesAMovedObjectFailsAndStops) {
  const auto scenario = moved_block_scenario();
  Rig rig;
  rig.build(truth_objects(scenario), ik(rig.model, down_at(work_point(0.05))));
  // The model's block top is 11 cm high; the tips start at 14.9 cm: expect contact after 3.9 cm.
  Primitive p;
  p.kind = PrimitiveKind::kMove;
  p.X_WT = world_axes_at(rig.sim->X_WE().translation());
  p.displacement_T << 0, 0, -0.039, 0, 0, 0;
  p.guards.force << 0, 0, 5.0, 0, 0, 0;
  p.max_guard_m = 0.01;
  const double z0 = rig.sim->X_WE().translation().z();
  ASSERT_EQ(rig.ctl->start(p, rig.input()), "");
  rig.run(10.0);
  EXPECT_EQ(rig.ctl->report().termination, Termination::kGuardNotMet);
  EXPECT_EQ(rig.ctl->report().message, "guard not met within max displacement (0.0490 m, 0.0000 rad)");
  rig.settle(0.5);
  // Stopped at the maximum displacement (4.9 cm down), not in contact with anything.
  EXPECT_NEAR(rig.sim->X_WE().translation().z(), z0 - 0.049, 0.001);
  EXPECT_LT((rig.model.X_WB.linear() * robot::jacobian(rig.model, rig.sim->q()).topRows<3>() * rig.sim->qd()).norm(), 1e-3);
  EXPECT_FALSE(rig.touching("block"));
  EXPECT_FALSE(rig.touching("table"));
}

TEST(HybridController, UnexpectedObstacleTripsTheSafetyGuardAndStopsTheMotion) {
  const auto scenario = moved_block_scenario();
  Rig rig;
  rig.build(truth_objects(scenario), ik(rig.model, down_at(work_point(0.05))));
  // A free-space Move along +y; the truth has a post the model lacks at y = -0.03.
  Primitive p;
  p.kind = PrimitiveKind::kMove;
  p.X_WT = world_axes_at(rig.sim->X_WE().translation());
  p.displacement_T << 0, 0.2, 0, 0, 0, 0;
  ASSERT_EQ(rig.ctl->start(p, rig.input()), "");
  double peak = 0;
  rig.run(10.0, [&] { peak = std::max(peak, rig.sim->wrench_S_true().head<3>().norm()); });
  const auto& r = rig.ctl->report();
  EXPECT_TRUE(r.termination == Termination::kSafetyHold || r.termination == Termination::kSafetyComply)
      << to_string(r.termination) << ": " << r.message;
  EXPECT_NE(r.message.find("unexpected obstacle"), std::string::npos) << r.message;
  const double y_stop = rig.sim->X_WE().translation().y();
  rig.settle(0.5, [&] { peak = std::max(peak, rig.sim->wrench_S_true().head<3>().norm()); });
  // Stopped short of the commanded 20 cm, and the force never reached the hard safety limit.
  EXPECT_LT(rig.sim->X_WE().translation().y(), p.X_WT.translation().y() + 0.15);
  EXPECT_NEAR(rig.sim->X_WE().translation().y(), y_stop, 0.003);
  EXPECT_LT(peak, 60.0);
  EXPECT_TRUE(rig.touching("post"));
}

TEST(HybridController, ArmCollisionInvisibleToTheWristIsDetectedFromJointTrackingErrors) {
  const auto scenario = moved_block_scenario();
  Rig rig;
  rig.build(truth_objects(scenario), ik(rig.model, down_at(work_point(0.05))));
  // Moving along -y swings the forearm into the tall pillar the model lacks.
  Primitive p;
  p.kind = PrimitiveKind::kMove;
  p.X_WT = world_axes_at(rig.sim->X_WE().translation());
  p.displacement_T << 0, -0.2, 0, 0, 0, 0;
  ASSERT_EQ(rig.ctl->start(p, rig.input()), "");
  bool link_hit = false;
  rig.run(10.0, [&] {
    for (const auto& c : rig.sim->contacts()) link_hit = link_hit || (c.a.rfind("link", 0) == 0 && c.b == "pillar") || (c.b.rfind("link", 0) == 0 && c.a == "pillar");
  });
  ASSERT_TRUE(link_hit) << "the test geometry must make an arm link hit the pillar";
  const auto& r = rig.ctl->report();
  EXPECT_TRUE(r.termination == Termination::kSafetyHold || r.termination == Termination::kSafetyComply) << r.message;
  EXPECT_NE(r.message.find("tracking error"), std::string::npos) << r.message;
}

// Pure controller tests with synthetic sensor input (no physics).
struct Bench {
  robot::RobotModel model = puma();
  control::DynamicModel dyn = control::make_dynamic_model(model);
  control::ControllerParams params;
  std::unique_ptr<control::HybridController> ctl;
  control::ControllerInput in;
  Bench() {
    in.q = ik(model, down_at(work_point()));
    ctl = std::make_unique<control::HybridController>(dyn, params);
    ctl->reset(in);
  }
  Pose T() const { return world_axes_at(model.X_WB * robot::flange_pose(model, in.q) * Vector3(0, 0, 0)); }
  void force_W(const Vector3& f) {
    const Pose X_WS = model.X_WB * robot::flange_pose(model, in.q) * params.X_ES;
    in.F_S.head<3>() = X_WS.linear().transpose() * f;
    in.F_S.tail<3>().setZero();
  }
  // A perfect servo: the arm is where it is commanded (the wrench stays as set, in W).
  void steps(int n) {
    for (int i = 0; i < n; ++i) {
      const Pose X_WS = model.X_WB * robot::flange_pose(model, in.q) * params.X_ES;
      const Vector3 f_W = X_WS.linear() * in.F_S.head<3>();
      in.q = ctl->step(in, 0.001).q_cmd;
      force_W(f_W);
    }
  }
};

TEST(HybridController, GuardsAreFilteredThroughTheSelectionMatrix) {
  Bench b;
  Primitive p;
  p.kind = PrimitiveKind::kSlide;
  p.X_WT = b.T();
  p.selection = control::Selection::from_string("PPFPPP");
  p.preload_T << 0, 0, -10, 0, 0, 0;
  p.displacement_T << 0.05, 0, 0, 0, 0, 0;
  p.guards.force << 6, 0, 5, 0, 0, 0;  // f_z is force controlled: that guard is dropped (B.2)
  ASSERT_EQ(b.ctl->start(p, b.in), "");
  b.force_W(Vector3(0, 0, -10));  // |f_z| = 10 > 5, but z is an F axis
  b.steps(100);
  EXPECT_TRUE(b.ctl->running());
  b.force_W(Vector3(6.5, 0, -10));  // f_x on a P axis crosses its guard
  b.steps(100);
  EXPECT_EQ(b.ctl->report().termination, Termination::kGuard);
  EXPECT_EQ(b.ctl->report().guard_axis, 0);
}

TEST(HybridController, PositionGuardActsOnForceControlledAxes) {
  Bench b;
  Primitive p;
  p.kind = PrimitiveKind::kSlide;
  p.X_WT = b.T();
  p.selection = control::Selection::from_string("PPFPPP");
  p.preload_T << 0, 0, -10, 0, 0, 0;
  p.displacement_T << 0.05, 0, 0, 0, 0, 0;
  p.guards.position << 0, 0, 0.005, 0, 0, 0;  // falling off an edge along z (a position guard; §8.4.1 uses an acceleration guard)
  ASSERT_EQ(b.ctl->start(p, b.in), "");
  b.force_W(Vector3(0, 0, 0));  // no support: force control drives z down at its speed limit
  b.steps(400);
  EXPECT_EQ(b.ctl->report().termination, Termination::kGuard) << b.ctl->report().message;
  EXPECT_EQ(b.ctl->report().guard_axis, 2);
}

TEST(HybridController, SmallStaticUnexpectedForceHoldsLargeOneComplies) {
  for (const double f : {70.0, 150.0}) {
    Bench b;
    Primitive p;
    p.kind = PrimitiveKind::kMove;
    p.X_WT = b.T();
    p.displacement_T << 0.05, 0, 0, 0, 0, 0;
    ASSERT_EQ(b.ctl->start(p, b.in), "");
    b.force_W(Vector3(0, 0, 0));
    b.steps(50);
    const Pose before = b.ctl->commanded_X_WE();
    b.force_W(Vector3(f, 0, 0));  // the tool pushes +x on something: above max_force_N (60 N)
    b.steps(1);
    const auto t = b.ctl->report().termination;
    const Pose at_trip = b.ctl->commanded_X_WE();
    b.steps(200);
    const double dx = (b.ctl->commanded_X_WE().translation() - at_trip.translation()).x();
    if (f < 100) {
      EXPECT_EQ(t, Termination::kSafetyHold) << b.ctl->report().message;
      EXPECT_NEAR(dx, 0.0, 1e-9);  // holds the commanded pose
    } else {
      EXPECT_EQ(t, Termination::kSafetyComply) << b.ctl->report().message;
      EXPECT_LT(dx, -0.005);  // yields against the force it exerts
    }
    EXPECT_LE(at_trip.translation().x(), before.translation().x() + 1e-12);  // no further advance
  }
}

TEST(HybridController, RejectsASlideWithoutAForcePreload) {
  Bench b;
  Primitive p;
  p.kind = PrimitiveKind::kSlide;
  p.X_WT = b.T();
  p.selection = control::Selection::from_string("PPFFPP");
  p.displacement_T << 0, 0.05, 0, 0, 0, 0;
  EXPECT_EQ(b.ctl->start(p, b.in), "Slide: needs a non-zero force preload along a force-controlled axis");
  EXPECT_EQ(b.ctl->report().termination, Termination::kRejected);
  p.preload_T << 0, 0, -10, 0, 0, 0;
  p.displacement_T << 0, 0, 0.01, 0, 0, 0;
  EXPECT_EQ(b.ctl->start(p, b.in),
            "Slide: displacement component p_z is on a force-controlled axis (selection PPFFPP)");
}

TEST(HybridController, MoveFollowsATrapezoidalProfileWithinTheRateLimits) {
  Bench b;
  Primitive p;
  p.kind = PrimitiveKind::kMove;
  p.X_WT = b.T();
  p.displacement_T << 0.1, 0, 0, 0, 0, 0;
  ASSERT_EQ(b.ctl->start(p, b.in), "");
  double x_prev = b.ctl->commanded_X_WE().translation().x(), v_prev = 0, vmax = 0, amax = 0;
  int n = 0;
  while (b.ctl->running() && n < 5000) {
    b.in.q = b.ctl->step(b.in, 0.001).q_cmd;  // a perfect servo
    const double x = b.ctl->commanded_X_WE().translation().x();
    const double v = (x - x_prev) / 0.001;
    vmax = std::max(vmax, v);
    amax = std::max(amax, std::abs(v - v_prev) / 0.001);
    x_prev = x;
    v_prev = v;
    ++n;
  }
  EXPECT_EQ(b.ctl->report().termination, Termination::kCompleted);
  // 0.1 m at 0.1 m/s and 0.5 m/s^2: 0.2 s ramps + 0.8 s cruise = 1.2 s.
  EXPECT_NEAR(n * 0.001, 1.2, 0.01);
  EXPECT_LT(vmax, 0.1 + 1e-6);
  EXPECT_LT(amax, 0.5 + 1e-3);
}

}  // namespace
}  // namespace teleprog::workcell_test
