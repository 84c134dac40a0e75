#pragma once
// Test rig shared by the workcell tests: the PUMA 560 model, a table, the Bullet sim and the hybrid
// controller stepped together at the physics rate.

#include "common/geometry/rpy.h"
#include "common/robot/kinematics.h"
#include "common/robot/robot_model.h"
#include "remote_workcell/control/hybrid_controller.h"
#include "remote_workcell/sim/workcell_sim.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

namespace teleprog::workcell_test {

using geometry::Pose;
using geometry::Vector3;
using geometry::Vector6;
using robot::Joints;

inline robot::RobotModel puma() {
  return robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
}

/// Flange pointing straight down (z_E = -z_W, x_E = x_W) at p_W.
inline Pose down_at(const Vector3& p_W) {
  return geometry::make_pose(Vector3(1, -1, -1).asDiagonal().toDenseMatrix(), p_W);
}

/// An IK solution within the limits for a flange pose, elbow up and wrist not flipped preferred.
inline Joints ik(const robot::RobotModel& model, const Pose& X_WE) {
  const auto r = robot::inverse_kinematics(model, model.X_WB.inverse() * X_WE);
  for (const char* branch : {"rdn", "run", "lun", "ldn", "ruf", "luf", "rdf", "ldf"}) {
    const auto* s = r.find(branch);
    if (s && s->within_limits) return s->q;
  }
  ADD_FAILURE() << "no IK solution within limits for " << geometry::to_string(X_WE);
  return Joints::Zero();
}

constexpr double kTableTop = 0.07;  // table top height [m]
/// A well-conditioned working point of this PUMA's elbow-down branch (flange pointing down).
inline Vector3 work_point(double dz = 0.0) { return Vector3(0.65, -0.15, 0.25 + dz); }

inline sim::SimObject table(double friction = 0.5) {
  sim::SimObject t;
  t.name = "table";
  t.box_size_m = Vector3(0.6, 0.6, 0.05);
  t.parts_O = {};
  t.X_WO = geometry::make_pose(Eigen::Matrix3d::Identity(), Vector3(0.65, -0.15, kTableTop - 0.025));
  t.fixed = true;
  t.friction = friction;
  // parts_O must be non-empty: the box corners.
  std::vector<Vector3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back((i & 1) ? 0.3 : -0.3, (i & 2) ? 0.3 : -0.3, (i & 4) ? 0.025 : -0.025);
  t.parts_O.push_back(corners);
  return t;
}

inline sim::SimObject box(const std::string& name, const Vector3& size, const Pose& X_WO, bool fixed,
                          double mass = 0.3, double friction = 0.5) {
  sim::SimObject b;
  b.name = name;
  b.box_size_m = size;
  std::vector<Vector3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? size.x() / 2 : -size.x() / 2, (i & 2) ? size.y() / 2 : -size.y() / 2,
                         (i & 4) ? size.z() / 2 : -size.z() / 2);
  }
  b.parts_O.push_back(corners);
  b.X_WO = X_WO;
  b.fixed = fixed;
  b.mass_kg = mass;
  b.friction = friction;
  return b;
}

inline control::ControllerParams controller_params(const sim::SimOptions& o) {
  control::ControllerParams p;
  p.wrist_stiffness_N_per_m = o.wrist.stiffness_N_per_m;
  p.wrist_stiffness_Nm_per_rad = o.wrist.stiffness_Nm_per_rad;
  p.X_ES = o.wrist.X_ES;
  p.gripper_max_opening_m = o.gripper_geometry.max_opening_m;
  return p;
}

/// Tool tip height below the flange when pointing down (palm + fingers), see robot/geometry.h.
inline double tip_offset(const sim::SimOptions& o) {
  const auto& g = o.gripper_geometry;
  return g.palm_offset_m + g.palm_thickness_m + g.finger_length_m;
}

struct Rig {
  robot::RobotModel model = puma();
  sim::SimOptions options;
  std::unique_ptr<sim::WorkcellSim> sim;
  std::unique_ptr<control::HybridController> ctl;
  control::ControllerOutput out;

  void build(const std::vector<sim::SimObject>& objects, const Joints& q0,
             const control::ControllerParams* params = nullptr) {
    sim = std::make_unique<sim::WorkcellSim>(model, objects, options, q0);
    const control::ControllerParams p = params ? *params : controller_params(options);
    ctl = std::make_unique<control::HybridController>(sim->dynamic_model(), p);
    ctl->reset(input());
  }

  control::ControllerInput input() const {
    control::ControllerInput in;
    in.q = sim->q();
    in.qd = sim->qd();
    in.F_S = sim->wrench_S();
    const auto g = sim->gripper();
    in.gripper_opening_m = g.opening_m;
    in.grasp_detected = !g.grasped.empty();
    return in;
  }

  void step() {
    out = ctl->step(input(), sim->dt_s());
    sim->set_joint_torques(out.tau);
    sim->set_gripper_opening(out.gripper_opening_cmd_m);
    sim->step();
  }

  /// Steps until the primitive ends (or max_s); `each` runs after every step.
  void run(double max_s, const std::function<void()>& each = {}) {
    const double t_end = sim->time_s() + max_s;
    while (sim->time_s() < t_end) {
      step();
      if (each) each();
      if (!ctl->running()) break;
    }
  }

  void settle(double s, const std::function<void()>& each = {}) {
    const double t_end = sim->time_s() + s;
    while (sim->time_s() < t_end) {
      step();
      if (each) each();
    }
  }

  /// World-aligned task frame at the flange's current commanded position.
  Pose world_frame_at(const Vector3& p) const { return geometry::make_pose(Eigen::Matrix3d::Identity(), p); }

  /// Normal force the tool exerts on `object` [N] (sum over contact points).
  double contact_force(const std::string& object) const {
    double f = 0;
    for (const auto& c : sim->contacts()) {
      const bool tool = c.a == "palm" || c.a == "finger_left" || c.a == "finger_right" ||
                        c.b == "palm" || c.b == "finger_left" || c.b == "finger_right" ||
                        (!sim->gripper().grasped.empty() && (c.a == sim->gripper().grasped || c.b == sim->gripper().grasped));
      if (tool && (c.a == object || c.b == object)) f += c.normal_force_N;
    }
    return f;
  }
  bool touching(const std::string& object) const {
    for (const auto& c : sim->contacts()) {
      const bool tool = c.a == "palm" || c.a == "finger_left" || c.a == "finger_right" ||
                        c.b == "palm" || c.b == "finger_left" || c.b == "finger_right";
      if (tool && (c.a == object || c.b == object)) return true;
    }
    return false;
  }
};

}  // namespace teleprog::workcell_test
