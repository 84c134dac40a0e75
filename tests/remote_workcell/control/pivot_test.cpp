// Seed §8.4.2 and App. C: when a pivoting block's vertex/face contact becomes edge/face, the torque
// about the task frame's x axis jumps by f * l (f the contact force, l the edge length). App. C
// argues the jump is the same wherever it is measured; that holds when the contact force itself
// does not change (only its point of application moves). In the physics the friction along the
// edge also changes at the transition, so the raw torque at the sensor differs by r_z * delta f_y
// (checked below), while the sensor's wrench referred to the contact point shows f * l for any
// sensor placement.

#include "tests/remote_workcell/rig.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

namespace teleprog::workcell_test {
namespace {

using control::Primitive;
using control::PrimitiveKind;
using control::Termination;

Eigen::Matrix3d rot(const Vector3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

struct PivotResult {
  double jump_Nm = 0;        // tau_x(after) - tau_x(before) at the sensor, task axes
  double jump_T_Nm = 0;      // the same about the task frame origin p1 (the controller's reading)
  double jump_fy_N = 0;      // change of the tangential force along the edge
  double f_N = 0;            // block-table normal force after the transition
  double l_m = 0.04;
  bool transition = false;
  Termination termination = Termination::kNone;
  std::string message;
  Vector6 guard_wrench;      // controller's wrench at the T origin when its guard fired
};

PivotResult pivot(const Pose& X_ES, bool with_guard, const std::string& mode = "PPFPPP") {
  Rig rig;
  rig.options.wrist.X_ES = X_ES;
  rig.options.sensor.force_noise_std_N = 0.02;
  rig.options.sensor.torque_noise_std_Nm = 0.001;
  const double l = 0.04, alpha = 0.15, beta = 0.10, F_stick = 10.0;
  const Pose X_WE0 = down_at(work_point());
  // The held block: 4 x 4 x 3 cm, 15 cm out along the flange axis, tilted so that its bottom
  // corner p1 = (-2, -2, -1.5) cm (block frame) is lowest, the edge e = p1 -> p2 runs along +x_W.
  const Eigen::Matrix3d R_WO = rot(-Vector3::UnitY(), alpha) * rot(Vector3::UnitX(), beta);
  const Pose X_WO = geometry::make_pose(R_WO, X_WE0 * Vector3(0, 0, 0.15));
  rig.build({table(), box("block", Vector3(l, l, 0.03), X_WO, false, 0.2, 0.5)}, ik(rig.model, X_WE0));
  EXPECT_TRUE(rig.sim->attach("block"));
  rig.settle(0.3);
  rig.ctl->tare(rig.input());  // the block's weight is payload, not contact
  PivotResult r;
  r.l_m = l;

  // Guarded approach: the vertex p1 lands on the table.
  Primitive down;
  down.kind = PrimitiveKind::kMove;
  down.X_WT = geometry::make_pose(Eigen::Matrix3d::Identity(), rig.sim->X_WE().translation());
  down.displacement_T << 0, 0, -0.03, 0, 0, 0;
  down.duration_s = 1.5;
  down.guards.force << 0, 0, 3.0, 0, 0, 0;
  EXPECT_EQ(rig.ctl->start(down, rig.input()), "");
  rig.run(5.0);
  EXPECT_EQ(rig.ctl->report().termination, Termination::kGuard) << rig.ctl->report().message;
  auto block_contacts = [&] {
    std::vector<Vector3> points;
    for (const auto& c : rig.sim->contacts()) {
      if ((c.a == "block" && c.b == "table") || (c.a == "table" && c.b == "block")) points.push_back(c.p_W);
    }
    return points;
  };
  const auto first = block_contacts();
  EXPECT_FALSE(first.empty());
  if (first.empty()) return r;
  Vector3 p1 = Vector3::Zero();
  for (const auto& p : first) p1 += p;
  p1 /= static_cast<double>(first.size());

  // Task frame {p1; (e x n)*, (e x n)* x n ... } of §8.4.2 with e = +x_W, n = +z_W:
  // y_T = e, z_T = n, x_T = y_T x z_T = -y_W.
  Eigen::Matrix3d R_WT;
  R_WT.col(0) = -Vector3::UnitY();
  R_WT.col(1) = Vector3::UnitX();
  R_WT.col(2) = Vector3::UnitZ();
  Primitive piv;
  piv.kind = PrimitiveKind::kPivot;
  piv.X_WT = geometry::make_pose(R_WT, p1);
  piv.selection = control::Selection::from_string(mode);
  piv.preload_T << 0, 0, -F_stick, 0, 0, 0;
  piv.displacement_T << 0, 0, 0, -(alpha + 0.08), 0, 0;  // lowers p2; 0.08 rad beyond the edge
  piv.duration_s = 3.0;
  piv.pivot_dim_m = l;
  if (with_guard) {
    piv.guards.force << 0, 0, 0, l * F_stick, 0, 0;  // GuardForce (0, <l F_stick, 0, 0>)
  }
  // Let the preload build up before pivoting (the approach stopped at 3 N).
  Primitive hold = piv;
  hold.kind = PrimitiveKind::kSlide;
  hold.displacement_T.setZero();
  hold.duration_s = 0.5;
  hold.guards = {};
  EXPECT_EQ(rig.ctl->start(hold, rig.input()), "");
  rig.run(2.0);
  EXPECT_EQ(rig.ctl->start(piv, rig.input()), "");
  struct Sample {
    double t, tau_x, f, ctl_tau_x, ctl_fy, rx;
  };
  std::vector<Sample> trace;
  double t_c = -1;
  rig.run(6.0, [&] {
    const Eigen::Matrix3d R_TS = R_WT.transpose() * rig.sim->X_WS().linear();
    const Vector3 tau_T = R_TS * rig.sim->wrench_S_true().tail<3>();  // at the sensor, task axes
    double f = 0;
    for (const auto& c : rig.sim->contacts()) {
      if ((c.a == "block" && c.b == "table") || (c.a == "table" && c.b == "block")) {
        f += c.normal_force_N;
        if (t_c < 0 && (c.p_W - p1).norm() > 0.5 * l) t_c = rig.sim->time_s();
      }
    }
    trace.push_back({rig.sim->time_s(), tau_T.x(), f, rig.ctl->wrench_T()(3), rig.ctl->wrench_T()(1),
                     (R_WT.transpose() * rig.sim->object("block")->X_WO.linear() * R_WO.transpose() * R_WT).eulerAngles(0, 1, 2)(0)});
  });
  r.termination = rig.ctl->report().termination;
  r.message = rig.ctl->report().message;
  r.guard_wrench = rig.ctl->report().final_F_T;
  r.transition = t_c > 0;
  if (!r.transition || with_guard) return r;
  if (std::getenv("PIVOT_TRACE")) {
    for (const auto& x : trace) {
      if (x.t > t_c - 0.2 && x.t < t_c + 0.8 && static_cast<int>(x.t * 1000) % 20 == 0) std::printf("%.3f %.4f %.3f ctl tau_x %.4f f_y %.3f rx %.4f\n", x.t - t_c, x.tau_x, x.f, x.ctl_tau_x, x.ctl_fy, x.rx);
    }
  }
  auto mean = [&](double t0, double t1, int what) {
    double s = 0;
    int n = 0;
    for (const auto& x : trace) {
      if (x.t >= t0 && x.t <= t1) {
        s += what == 0 ? x.tau_x : what == 1 ? x.f : what == 2 ? x.ctl_tau_x : x.ctl_fy;
        ++n;
      }
    }
    return n ? s / n : 0.0;
  };
  // Before: the last 80 ms of vertex/face contact; after: once the load has moved to the edge's far
  // vertex (the commanded rotation continues, p1 lifts), 0.3-0.4 s after p2 touched.
  r.jump_Nm = mean(t_c + 0.3, t_c + 0.4, 0) - mean(t_c - 0.1, t_c - 0.02, 0);
  r.jump_T_Nm = mean(t_c + 0.3, t_c + 0.4, 2) - mean(t_c - 0.1, t_c - 0.02, 2);
  r.jump_fy_N = mean(t_c + 0.3, t_c + 0.4, 3) - mean(t_c - 0.1, t_c - 0.02, 3);
  r.f_N = mean(t_c + 0.3, t_c + 0.4, 1);
  return r;
}

const Pose kSensorOnAxis = geometry::make_pose(Eigen::Matrix3d::Identity(), Vector3(0, 0, 0.05625));
const Pose kSensorOffset = geometry::make_pose(Eigen::Matrix3d::Identity(), Vector3(0.03, -0.02, 0.02));

// 15 % covers the contact's finite stiffness, Bullet's contact-point jitter on the edge and the
// change of lever while the block keeps rotating after the transition.
constexpr double kTolerance = 0.15;

TEST(PivotAppendixC, TorqueJumpFromTheSensorReferredToTheContactPointIsForceTimesEdgeLength) {
  // The seed's encoding: AssignMode (P, P, F, P, P, P), Force (<0, 0, -F_stick>, 0). The sensor's
  // wrench, referred to the task frame origin p1 (what the controller and its guard read), jumps
  // by f l for either sensor placement.
  for (const Pose& X_ES : {kSensorOnAxis, kSensorOffset}) {
    const PivotResult r = pivot(X_ES, false);
    ASSERT_TRUE(r.transition) << r.message;
    EXPECT_NEAR(std::abs(r.jump_T_Nm), r.f_N * r.l_m, kTolerance * r.f_N * r.l_m)
        << "sensor at " << X_ES.translation().transpose() << ", f " << r.f_N;
  }
}

TEST(PivotAppendixC, WithPositionControlledTangentsTheSensorAlsoSeesTheFrictionChange) {
  // With x, y position controlled, the friction force along the edge changes at the transition
  // too, and the sensor, ~0.13 m above the contact, adds its moment: the measured jump at the
  // sensor is f l - r_z * delta f_y (App. C's location independence needs a purely normal force).
  const PivotResult r = pivot(kSensorOnAxis, false);
  ASSERT_TRUE(r.transition);
  EXPECT_GT(std::abs(r.jump_fy_N), 0.5);
  EXPECT_GT(std::abs(std::abs(r.jump_Nm) - r.f_N * r.l_m), kTolerance * r.f_N * r.l_m);
}

TEST(PivotAppendixC, PivotGuardOnTauXTerminatesAtTheEdgeFaceTransition) {
  const PivotResult r = pivot(geometry::make_pose(Eigen::Matrix3d::Identity(), Vector3(0, 0, 0.05625)), true);
  EXPECT_TRUE(r.transition);
  EXPECT_EQ(r.termination, Termination::kGuard) << r.message;
  EXPECT_GE(std::abs(r.guard_wrench(3)), 0.04 * 10.0 * 0.999);
}

}  // namespace
}  // namespace teleprog::workcell_test
