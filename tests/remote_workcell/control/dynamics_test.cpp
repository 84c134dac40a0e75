#include "remote_workcell/control/dynamics.h"

#include "common/robot/limits.h"
#include "tests/remote_workcell/rig.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <random>

namespace teleprog::workcell_test {
namespace {

Joints random_q(const robot::RobotModel& m, std::mt19937& rng) {
  Joints q;
  for (int i = 0; i < 6; ++i) {
    std::uniform_real_distribution<double> u(m.limits[i].lower_rad, m.limits[i].upper_rad);
    q(i) = u(rng);
  }
  return q;
}

control::DynamicModel with_payload() {
  control::DynamicOptions o;
  o.payload.mass_kg = 0.7;
  o.payload.p_6oCm_6 = Vector3(0.01, -0.02, 0.09);
  o.payload.I_Cm_6 = Vector3(1e-3, 2e-3, 1.5e-3).asDiagonal();
  return control::make_dynamic_model(puma(), o);
}

TEST(Dynamics, GravityTorqueIsTheGradientOfPotentialEnergy) {
  const auto model = with_payload();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Joints q = random_q(model.kinematics, rng);
    const Joints g = control::gravity_torque(model, q);
    for (int i = 0; i < 6; ++i) {
      const double h = 1e-6;
      const double dV = (control::potential_energy(model, q + h * Joints::Unit(i)) -
                         control::potential_energy(model, q - h * Joints::Unit(i))) / (2 * h);
      // Central differences of a smooth function: error O(h^2 * V''') ~ 1e-9 N m; 1e-6 allows round-off.
      EXPECT_NEAR(g(i), dV, 1e-6) << "joint " << i + 1 << " trial " << trial;
    }
  }
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  const auto model = with_payload();
  std::mt19937 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const Joints q = random_q(model.kinematics, rng);
    // The raw RNE columns (before symmetrising) must already be symmetric.
    geometry::Matrix6 raw;
    const Joints g = control::gravity_torque(model, q);
    for (int i = 0; i < 6; ++i) raw.col(i) = control::inverse_dynamics(model, q, Joints::Zero(), Joints::Unit(i)) - g;
    EXPECT_LT((raw - raw.transpose()).cwiseAbs().maxCoeff(), 1e-10);
    Eigen::SelfAdjointEigenSolver<geometry::Matrix6> eig(control::mass_matrix(model, q));
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST(Dynamics, CoriolisTermsSatisfyThePowerBalance) {
  // qd' c(q, qd) = 1/2 qd' Mdot qd (passivity of the rigid-body equations), Mdot by differences.
  const auto model = with_payload();
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Joints q = random_q(model.kinematics, rng);
    Joints qd;
    for (int i = 0; i < 6; ++i) qd(i) = n(rng);
    const Joints c = control::inverse_dynamics(model, q, qd, Joints::Zero()) - control::gravity_torque(model, q);
    const double h = 1e-6;
    const geometry::Matrix6 Mdot = (control::mass_matrix(model, q + h * qd) - control::mass_matrix(model, q - h * qd)) / (2 * h);
    // Both sides are O(1) N m rad/s; the difference quotient is good to ~1e-8.
    EXPECT_NEAR(qd.dot(c), 0.5 * qd.dot(Mdot * qd), 1e-6) << "trial " << trial;
  }
}

TEST(Dynamics, ArmatureAddsReflectedMotorInertiaOnTheJointAxis) {
  const auto m = puma();
  control::DynamicOptions with, without;
  without.add_armature = false;
  const auto a = control::make_dynamic_model(m, with);
  const auto b = control::make_dynamic_model(m, without);
  const Joints q = (Joints() << 0.1, -0.5, 0.4, 0.3, 0.6, -0.2).finished();
  const geometry::Matrix6 dM = control::mass_matrix(a, q) - control::mass_matrix(b, q);
  // Joint 6's own inertia gains exactly Jm G^2 (its rotor spins about its own axis only).
  const double ja6 = m.links[5].motor_inertia_kgm2 * m.links[5].gear_ratio * m.links[5].gear_ratio;
  EXPECT_NEAR(dM(5, 5), ja6, 1e-9);
  EXPECT_NEAR(a.armature_kgm2[0], 0.0002 * 62.6111 * 62.6111, 1e-9);
  // Gravity is unaffected (a rotor on its axis adds no moment arm).
  EXPECT_LT((control::gravity_torque(a, q) - control::gravity_torque(b, q)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Dynamics, ZeroMassLinkGetsTheConfiguredMinimum) {
  const auto m = puma();
  ASSERT_EQ(m.links[0].mass_kg, 0.0);
  control::DynamicOptions o;
  o.min_link_mass_kg = 0.5;
  EXPECT_EQ(control::make_dynamic_model(m, o).links[0].mass_kg, 0.5);
}

}  // namespace
}  // namespace teleprog::workcell_test
