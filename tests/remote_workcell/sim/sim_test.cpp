#include "remote_workcell/sim/workcell_sim.h"

#include "tests/remote_workcell/rig.h"

#include <gtest/gtest.h>

#include <random>

namespace teleprog::workcell_test {
namespace {

TEST(WorkcellSim, BulletLinkFramesMatchTheModelsForwardKinematics) {
  const auto model = puma();
  sim::SimOptions o;
  sim::WorkcellSim s(model, {}, o, Joints::Zero());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    Joints q;
    for (int i = 0; i < 6; ++i) {
      std::uniform_real_distribution<double> u(model.limits[i].lower_rad, model.limits[i].upper_rad);
      q(i) = u(rng);
    }
    s.set_joint_state(q);
    const auto fk = robot::forward_kinematics(model, q);
    for (int i = 1; i <= 6; ++i) {
      const Pose X = model.X_WB * fk.X_BL[i - 1];
      // Bullet composes quaternions in double precision: agreement to ~1e-12 m.
      EXPECT_LT(geometry::translation_distance(s.X_WL_bullet(i), X), 1e-9) << "link " << i;
      EXPECT_LT(geometry::rotation_angle(s.X_WL_bullet(i), X), 1e-9) << "link " << i;
    }
  }
}

TEST(WorkcellSim, JointAccelerationsMatchTheModelsInverseDynamics) {
  // tau = M_arm(q) qdd + g(q) from our RNE must produce qdd in Bullet: in the first step the
  // gripper on the wrist spring pushes only with its static weight (it starts at equilibrium),
  // so the arm accelerates as the payload-free model plus the payload's gravity.
  const auto model = puma();
  sim::SimOptions o;
  o.joint_viscous_friction = false;
  o.joint_limits = false;
  control::DynamicOptions bare = o.dynamics;
  const auto arm = control::make_dynamic_model(model, bare);
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Joints q, qdd;
    for (int i = 0; i < 6; ++i) {
      q(i) = 0.8 * n(rng);
      qdd(i) = n(rng);
    }
    sim::WorkcellSim s(model, {}, o, q);
    const Joints tau = control::mass_matrix(arm, q) * qdd + control::gravity_torque(s.dynamic_model(), q);
    s.set_joint_torques(tau);
    s.step();
    const Joints measured = s.qd() / s.dt_s();
    // One explicit step from rest: qd = qdd dt exactly up to the solver; 1 % of |qdd| tolerance.
    // The gripper's static equilibrium is linearised (small-angle wrist deflection), which leaves
    // ~1e-3 N m on the light wrist joints: 2 % of |qdd| plus 0.02 rad/s^2.
    EXPECT_LT((measured - qdd).cwiseAbs().maxCoeff(), 0.02 * qdd.cwiseAbs().maxCoeff() + 0.02)
        << "trial " << trial << "\nmeasured " << measured.transpose() << "\nwanted   " << qdd.transpose();
  }
}

double gravity_drift(const Joints& q0, bool limits) {
  const auto model = puma();
  sim::SimOptions o;
  o.joint_limits = limits;
  sim::WorkcellSim s(model, {}, o, q0);
  const Pose X0 = s.X_WE();
  double worst = 0;
  while (s.time_s() < 2.0) {
    s.set_joint_torques(control::gravity_torque(s.dynamic_model(), s.q()));
    s.step();
    worst = std::max(worst, geometry::translation_distance(s.X_WE(), X0));
  }
  return worst;
}

TEST(WorkcellSim, GravityCompensationAloneHoldsTheArmStillAtQn) {
  // qn = (0, pi/4, pi, 0, pi/4, 0) lies beyond the file's joint-3 limit (+-2.356 rad), so this
  // check runs without the hard stops. No PD: the gravity feed-forward alone must hold the arm.
  const auto model = puma();
  EXPECT_LT(gravity_drift(model.configuration("qn"), false), 1e-3);
}

TEST(WorkcellSim, GravityCompensationAloneHoldsTheArmStillAtAWorkingPose) {
  const auto model = puma();
  EXPECT_LT(gravity_drift(ik(model, down_at(work_point(0.1))), true), 1e-3);
}

TEST(WorkcellSim, WithoutGravityCompensationTheArmFalls) {
  // The counter-check: the drift test above can fail.
  const auto model = puma();
  sim::SimOptions o;
  sim::WorkcellSim s(model, {}, o, ik(model, down_at(work_point(0.1))));
  const Pose X0 = s.X_WE();
  s.step(0.5);
  EXPECT_GT(geometry::translation_distance(s.X_WE(), X0), 0.01);
}

TEST(WorkcellSim, ForceSensorReadsZeroInFreeSpaceAtRest) {
  const auto model = puma();
  sim::SimOptions o;
  o.sensor.force_noise_std_N = 0;
  o.sensor.torque_noise_std_Nm = 0;
  const Joints q0 = ik(model, down_at(work_point(0.1)));
  sim::WorkcellSim s(model, {}, o, q0);
  for (int i = 0; i < 200; ++i) {
    s.set_joint_torques(control::gravity_torque(s.dynamic_model(), s.q()));
    s.step();
  }
  // The gripper starts at its static wrist deflection: the calibrated reading stays ~0
  // (residual from the arm's tiny motion; 0.05 N is 1 % of a typical contact force).
  EXPECT_LT(s.wrench_S_true().head<3>().norm(), 0.05);
  EXPECT_LT(s.wrench_S_true().tail<3>().norm(), 0.005);
}

TEST(WorkcellSim, SensorNoiseIsSeededAndHasTheConfiguredSpread) {
  const auto model = puma();
  sim::SimOptions o;
  o.sensor.force_noise_std_N = 0.2;
  o.sensor.seed = 42;
  sim::WorkcellSim a(model, {}, o, Joints::Zero());
  sim::WorkcellSim b(model, {}, o, Joints::Zero());
  double sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Vector6 wa = a.wrench_S(), wb = b.wrench_S();
    ASSERT_EQ(wa, wb);  // same seed, same sequence
    sum2 += (wa(0) - a.wrench_S_true()(0)) * (wa(0) - a.wrench_S_true()(0));
  }
  // Sample std of 4000 draws: relative standard error ~1.1 %; allow 5 %.
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2, 0.01);
}

TEST(WorkcellSim, GripperDetectsAGraspAndCarriesTheObject) {
  const auto model = puma();
  sim::SimOptions o;
  o.initial_opening_m = 0.07;
  // Fingertips end 1 cm above the table (tips 151.25 mm below the flange); start 3 cm higher.
  const double flange_z = kTableTop + 0.01 + tip_offset(o);
  const Pose X_WE = down_at(Vector3(0.65, -0.15, flange_z + 0.03));
  const Joints q0 = ik(model, X_WE);
  // Block 4 cm wide along the fingers' closing axis (y_E = -y_W), resting on the table between
  // the finger pads.
  const auto block = box("block", Vector3(0.03, 0.04, 0.04),
                         geometry::make_pose(Eigen::Matrix3d::Identity(), Vector3(0.65, -0.15, kTableTop + 0.02)), false, 0.2);
  sim::WorkcellSim s(model, {table(), block}, o, q0);
  control::ControllerParams p = controller_params(o);
  control::HybridController ctl(s.dynamic_model(), p);
  auto input = [&] {
    control::ControllerInput in;
    in.q = s.q();
    in.qd = s.qd();
    in.F_S = s.wrench_S();
    in.gripper_opening_m = s.gripper().opening_m;
    in.grasp_detected = !s.gripper().grasped.empty();
    return in;
  };
  ctl.reset(input());
  auto run = [&](double seconds) {
    for (double t = 0; t < seconds && (t == 0 || ctl.running()); t += s.dt_s()) {
      const auto out = ctl.step(input(), s.dt_s());
      s.set_joint_torques(out.tau);
      s.set_gripper_opening(out.gripper_opening_cmd_m);
      s.step();
    }
  };
  // Lower 3 cm around the block, grasp, lift 5 cm.
  control::Primitive down;
  down.kind = control::PrimitiveKind::kMove;
  down.X_WT = geometry::make_pose(Eigen::Matrix3d::Identity(), X_WE.translation());
  down.displacement_T << 0, 0, -0.03, 0, 0, 0;
  ASSERT_EQ(ctl.start(down, input()), "");
  run(3.0);
  ASSERT_EQ(ctl.report().termination, control::Termination::kCompleted) << ctl.report().message;
  control::Primitive grasp;
  grasp.kind = control::PrimitiveKind::kGrasp;
  ASSERT_EQ(ctl.start(grasp, input()), "");
  run(3.0);
  ASSERT_EQ(ctl.report().termination, control::Termination::kCompleted) << ctl.report().message;
  EXPECT_EQ(s.gripper().grasped, "block");
  EXPECT_GE(std::min(s.gripper().squeeze_left_N, s.gripper().squeeze_right_N), o.gripper.grasp_force_N);
  control::Primitive up = down;
  up.X_WT = ctl.commanded_X_WE();
  up.X_WT.linear().setIdentity();
  up.displacement_T << 0, 0, 0.05, 0, 0, 0;
  ASSERT_EQ(ctl.start(up, input()), "");
  run(3.0);
  EXPECT_EQ(ctl.report().termination, control::Termination::kCompleted) << ctl.report().message;
  // Lifted with the tool: 5 cm up, minus the wrist sag under 0.2 kg (~0.4 mm).
  EXPECT_NEAR(s.object("block")->X_WO.translation().z(), kTableTop + 0.02 + 0.05, 0.003);
  // Release drops it.
  control::Primitive release;
  release.kind = control::PrimitiveKind::kRelease;
  ASSERT_EQ(ctl.start(release, input()), "");
  run(3.0);
  EXPECT_EQ(ctl.report().termination, control::Termination::kCompleted) << ctl.report().message;
  s.step(0.5);
  EXPECT_EQ(s.gripper().grasped, "");
  EXPECT_NEAR(s.object("block")->X_WO.translation().z(), kTableTop + 0.02, 0.003);
}

TEST(WorkcellSim, ClosingOnNothingIsReportedAsAFailedGrasp) {
  const auto model = puma();
  sim::SimOptions o;
  Rig rig;
  rig.build({table()}, ik(model, down_at(work_point(0.1))));
  control::Primitive grasp;
  grasp.kind = control::PrimitiveKind::kGrasp;
  ASSERT_EQ(rig.ctl->start(grasp, rig.input()), "");
  rig.run(4.0);
  EXPECT_EQ(rig.ctl->report().termination, control::Termination::kGraspFailed) << rig.ctl->report().message;
  EXPECT_EQ(rig.sim->gripper().grasped, "");
}

TEST(WorkcellSim, RejectsAnInitialConfigurationBeyondTheLimits) {
  const auto model = puma();
  sim::SimOptions o;
  try {
    sim::WorkcellSim s(model, {}, o, model.configuration("qn"));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleprog::workcell_test
