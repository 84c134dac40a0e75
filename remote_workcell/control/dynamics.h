#pragma once
// Rigid-body dynamics of the 6R slave for the joint servo (seed §10.1: PD + gravity feed-forward):
// the recursive Newton-Euler inverse dynamics over the robot model's standard-DH chain, the
// gravity torque and the joint-space mass matrix. Bullet-free so the controller is testable alone;
// remote_workcell/sim builds its btMultiBody from the SAME effective parameters
// (make_dynamic_model), so model and simulation agree exactly.
//
// Effective parameters (DynamicOptions):
//  - a link with mass below min_link_mass_kg (PUMA link 1 has mass 0 in the data: its centre of
//    mass lies on joint axes, so only its inertia about joint 1 matters) gets that mass, and
//    every principal inertia below min_inertia_kgm2 is raised to it (Bullet needs positive ones);
//  - with add_armature, the reflected motor inertia Jm * G^2 is added to the link's inertia about
//    its own joint axis (u = (0, sin alpha_i, cos alpha_i) in Li), an approximation of the rotor
//    that keeps the model a plain rigid-body chain;
//  - an optional payload (the gripper hanging on the compliant wrist) is lumped into link 6.
// Frames: B robot base, Li DH link frames; gravity is given in W and mapped through model.X_WB.
// Units: kg, m, kg m^2, N m, rad.

#include "common/robot/robot_model.h"

#include <array>

namespace teleprog::control {

using robot::Joints;

struct LinkDynamics {
  double mass_kg = 0.0;
  geometry::Vector3 p_LoCm_L = geometry::Vector3::Zero();
  geometry::Matrix3 I_Cm_L = geometry::Matrix3::Zero();  ///< about the COM, in Li
};

struct Payload {
  double mass_kg = 0.0;
  geometry::Vector3 p_6oCm_6 = geometry::Vector3::Zero();  ///< COM in the flange frame
  geometry::Matrix3 I_Cm_6 = geometry::Matrix3::Zero();    ///< about its COM, flange axes
};

struct DynamicOptions {
  double min_link_mass_kg = 0.5;
  double min_inertia_kgm2 = 1e-4;
  bool add_armature = true;
  geometry::Vector3 gravity_W{0.0, 0.0, -9.81};  ///< [m/s^2]
  Payload payload;
};

struct DynamicModel {
  robot::RobotModel kinematics;           ///< DH rows, limits, X_WB (dynamic fields unused)
  std::array<LinkDynamics, 6> links{};    ///< effective parameters (see the header comment)
  std::array<double, 6> armature_kgm2{};  ///< Jm G^2 per joint (already inside links when added)
  geometry::Vector3 gravity_B = geometry::Vector3::Zero();  ///< gravity in the base frame
};

/// Effective dynamic model of `model` (see the header). @throws std::invalid_argument when a
/// link's inertia is not symmetric or a mass is negative or not finite.
DynamicModel make_dynamic_model(const robot::RobotModel& model, const DynamicOptions& options = {});

/// Recursive Newton-Euler: joint torques [N m] for q, qd [rad/s], qdd [rad/s^2] with gravity.
/// f_ext_B / tau_ext_B: an external wrench applied BY the environment ON link 6 at the flange
/// origin, base axes (default none).
Joints inverse_dynamics(const DynamicModel& model, const Joints& q, const Joints& qd,
                        const Joints& qdd,
                        const geometry::Vector3& f_ext_B = geometry::Vector3::Zero(),
                        const geometry::Vector3& tau_ext_B = geometry::Vector3::Zero());

/// Torques that hold the arm still at q against gravity: inverse_dynamics(q, 0, 0).
Joints gravity_torque(const DynamicModel& model, const Joints& q);

/// Joint-space inertia matrix M(q) (symmetric positive definite), column i = RNE(q, 0, e_i)
/// without gravity.
geometry::Matrix6 mass_matrix(const DynamicModel& model, const Joints& q);

/// Potential energy [J] of the chain at q (zero at the base origin); gravity_torque = dV/dq.
double potential_energy(const DynamicModel& model, const Joints& q);

}  // namespace teleprog::control
