#include "remote_workcell/control/hybrid_controller.h"

#include "common/robot/kinematics.h"
#include "common/robot/limits.h"
#include "common/robot/slave.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace teleprog::control {
namespace {

using geometry::Matrix3;
using geometry::Matrix6;

const char* kAxis[6] = {"f_x", "f_y", "f_z", "tau_x", "tau_y", "tau_z"};
const char* kDisp[6] = {"p_x", "p_y", "p_z", "o_x", "o_y", "o_z"};
const char* kAcc[6] = {"a_x", "a_y", "a_z", "alpha_x", "alpha_y", "alpha_z"};

std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

Pose exp_task(const Vector6& x) {
  Pose D = Pose::Identity();
  const Vector3 r = x.tail<3>();
  const double angle = r.norm();
  if (angle > 1e-15) D.linear() = Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
  D.translation() = x.head<3>();
  return D;
}

// Minimal time and acceleration time of a trapezoid over length L with limits v, a.
void trapezoid(double L, double v, double a, double* T, double* ta) {
  if (L <= 0) {
    *T = 0;
    *ta = 0;
  } else if (L >= v * v / a) {
    *ta = v / a;
    *T = L / v + *ta;
  } else {
    *ta = std::sqrt(L / a);
    *T = 2 * *ta;
  }
}

double profile(double t, double T, double ta, double D) {
  if (T <= 0 || t >= T) return D;
  if (t <= 0) return 0;
  const double v = D / (T - ta);
  const double a = v / ta;
  if (t < ta) return 0.5 * a * t * t;
  if (t <= T - ta) return v * (t - 0.5 * ta);
  return D - 0.5 * a * (T - t) * (T - t);
}

}  // namespace

Selection Selection::from_string(const std::string& pf) {
  Selection s;
  for (std::size_t i = 0; i < 6 && i < pf.size(); ++i) s.force[i] = pf[i] == 'F' || pf[i] == 'f';
  return s;
}

bool Selection::any_force() const {
  return std::any_of(force.begin(), force.end(), [](bool f) { return f; });
}

std::string Selection::to_string() const {
  std::string s;
  for (bool f : force) s += f ? 'F' : 'P';
  return s;
}

bool Guards::any() const {
  return force.cwiseAbs().maxCoeff() > 0 || position.cwiseAbs().maxCoeff() > 0 ||
         acceleration.cwiseAbs().maxCoeff() > 0;
}

const char* to_string(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::kHold: return "Hold";
    case PrimitiveKind::kMove: return "Move";
    case PrimitiveKind::kSlide: return "Slide";
    case PrimitiveKind::kPivot: return "Pivot";
    case PrimitiveKind::kGrasp: return "Grasp";
    case PrimitiveKind::kRelease: return "Release";
  }
  return "?";
}

const char* to_string(Termination t) {
  switch (t) {
    case Termination::kNone: return "none";
    case Termination::kCompleted: return "completed";
    case Termination::kGuard: return "guard";
    case Termination::kGuardNotMet: return "guard not met";
    case Termination::kSafetyHold: return "safety hold";
    case Termination::kSafetyComply: return "safety comply";
    case Termination::kUnreachable: return "unreachable";
    case Termination::kGraspFailed: return "grasp failed";
    case Termination::kTimeout: return "timeout";
    case Termination::kRejected: return "rejected";
  }
  return "?";
}

bool succeeded(Termination t) { return t == Termination::kCompleted || t == Termination::kGuard; }

HybridController::HybridController(const DynamicModel& model, const ControllerParams& params)
    : model_(model), params_(params) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("HybridController: ") + name + " must be positive, found " +
                                  std::to_string(v));
    }
  };
  positive(params.cartesian_hz, "cartesian_hz");
  positive(params.max_speed_m_per_s, "max_speed_m_per_s");
  positive(params.max_accel_m_per_s2, "max_accel_m_per_s2");
  positive(params.max_rot_speed_rad_per_s, "max_rot_speed_rad_per_s");
  positive(params.max_rot_accel_rad_per_s2, "max_rot_accel_rad_per_s2");
  positive(params.force_time_constant_s, "force_time_constant_s");
  positive(params.max_force_N, "max_force_N");
  positive(params.max_torque_Nm, "max_torque_Nm");
  positive(params.wrist_stiffness_N_per_m.minCoeff(), "wrist_stiffness_N_per_m");
  positive(params.wrist_stiffness_Nm_per_rad.minCoeff(), "wrist_stiffness_Nm_per_rad");
}

Pose HybridController::flange_in_world(const Joints& q) const {
  return model_.kinematics.X_WB * robot::flange_pose(model_.kinematics, q);
}

void HybridController::reset(const ControllerInput& in) {
  q_cmd_ = in.q;
  qd_cmd_.setZero();
  X_WEc_ = flange_in_world(in.q);
  prim_ = Primitive{};
  prim_.X_WT = X_WEc_;
  X_TE0_ = Pose::Identity();
  x_.setZero();
  x_start_.setZero();
  running_ = reacting_ = comply_ = false;
  opening_cmd_ = in.gripper_opening_m;
  have_prev_ = false;
  report_ = Report{};
  F_T_ = wrench_in_T(in);
}

double HybridController::unexpected_force_N() const {
  // A Move that starts in contact (e.g. lifting off after a guarded approach) sees the start force
  // fade to zero: that is the contact being left, not an obstacle. Count only growth of |f| and
  // the change across the start force's direction.
  const Vector3 f = F_T_.head<3>();
  const Vector3 f0 = F_start_.head<3>();
  const Vector3 delta = f - f0;
  const double f0_norm = f0.norm();
  if (f0_norm < 1e-9) return delta.norm();
  const Vector3 u = f0 / f0_norm;
  const Vector3 across = delta - delta.dot(u) * u;
  return std::max(f.norm() - f0_norm, across.norm());
}

Vector3 HybridController::p_WTo_now() const {
  // Only the commanded (P-axis) translation carries the contact point along: compliance on an F
  // axis presses into the surface, and the contact point stays on it (a pivot's edge stays put).
  Vector3 t = x_.head<3>();
  for (int i = 0; i < 3; ++i) {
    if (prim_.selection.force[i]) t(i) = 0.0;
  }
  return prim_.X_WT * t;
}

void HybridController::set_payload(double mass_kg, const Vector3& p_SoCm_S) {
  if (!std::isfinite(mass_kg) || mass_kg < 0 || !p_SoCm_S.allFinite()) {
    throw std::invalid_argument("set_payload: mass must be finite and >= 0 and the centre finite, got " +
                                std::to_string(mass_kg) + " kg");
  }
  payload_mass_kg_ = mass_kg;
  p_SoCm_S_ = mass_kg > 0 ? p_SoCm_S : Vector3::Zero();
}

Vector6 HybridController::payload_reading_S(const Joints& q) const {
  return payload_reading_S(flange_in_world(q) * params_.X_ES);
}

Vector6 HybridController::payload_reading_S(const Pose& X_WS) const {
  Vector6 w = Vector6::Zero();
  if (payload_mass_kg_ <= 0) return w;
  const Vector3 weight_S = X_WS.linear().transpose() * (payload_mass_kg_ * params_.gravity_W);
  w.head<3>() = -weight_S;                       // the reading is minus the external wrench
  w.tail<3>() = -p_SoCm_S_.cross(weight_S);
  return w;
}

Vector6 HybridController::contact_wrench_S(const ControllerInput& in, const Pose& X_WS) const {
  return in.F_S - bias_S_ - payload_reading_S(X_WS);
}

Vector6 HybridController::wrench_in_T(const ControllerInput& in) const {
  return wrench_in_T(in, flange_in_world(in.q) * params_.X_ES);
}

Vector6 HybridController::wrench_in_T(const ControllerInput& in, const Pose& X_WS) const {
  const Matrix3 R_TW = prim_.X_WT.linear().transpose();
  const Vector6 F_S = contact_wrench_S(in, X_WS);
  const Vector3 f_W = X_WS.linear() * F_S.head<3>();
  const Vector3 t_W = X_WS.linear() * F_S.tail<3>() +
                      (X_WS.translation() - p_WTo_now()).cross(f_W);
  Vector6 F;
  F.head<3>() = R_TW * f_W;
  F.tail<3>() = R_TW * t_W;
  return F;
}

std::string HybridController::start(const Primitive& p, const ControllerInput& in) {
  auto reject = [&](const std::string& why) {
    report_ = Report{};
    report_.kind = p.kind;
    report_.termination = Termination::kRejected;
    report_.message = std::string(to_string(p.kind)) + ": " + why;
    return report_.message;
  };
  if (!geometry::is_finite(p.X_WT) || !p.preload_T.allFinite() || !p.displacement_T.allFinite() ||
      !p.velocity_T.allFinite() || !std::isfinite(p.duration_s) || p.duration_s < 0) {
    return reject("non-finite or negative parameter");
  }
  const Selection& S = p.selection;
  for (int i = 0; i < 6; ++i) {
    if (S.force[i] && p.displacement_T(i) != 0) {
      return reject(std::string("displacement component ") + kDisp[i] +
                    " is on a force-controlled axis (selection " + S.to_string() + ")");
    }
  }
  if (p.kind == PrimitiveKind::kSlide || p.kind == PrimitiveKind::kPivot) {
    bool preload = false;
    for (int i = 0; i < 6; ++i) preload = preload || (S.force[i] && p.preload_T(i) != 0);
    if (!S.any_force()) return reject("needs at least one force-controlled axis");
    if (!preload) return reject("needs a non-zero force preload along a force-controlled axis");
  }
  if (p.kind == PrimitiveKind::kPivot && p.displacement_T.head<3>().norm() > 0) {
    return reject("a pivot is a rotation about the task frame origin (no translation)");
  }
  prim_ = p;
  prim_.X_WT.linear() = geometry::orthonormalize(p.X_WT.linear());
  if (prim_.max_guard_m < 0) prim_.max_guard_m = params_.max_guard_m;
  if (prim_.max_guard_rad < 0) prim_.max_guard_rad = params_.max_guard_rad;
  X_TE0_ = prim_.X_WT.inverse() * X_WEc_;
  x_.setZero();
  x_start_.setZero();
  F_T_ = wrench_in_T(in);
  F_start_ = F_T_;
  F_T_prev_ = F_T_;
  have_prev_ = false;
  a_T_.setZero();
  force_rate_ = 0;
  t_ = 0;
  reacting_ = comply_ = false;
  saturated_ = false;
  report_ = Report{};
  report_.kind = p.kind;
  report_.peak_F_T.setZero();

  // Timing over the (possibly extended) displacement.
  const double Lt = prim_.displacement_T.head<3>().norm();
  const double Lr = prim_.displacement_T.tail<3>().norm();
  const bool guarded = prim_.guards.any();
  plan_scale_ = 1.0;
  if (guarded) {
    if (Lt == 0 && Lr == 0) return reject("a guarded motion needs a displacement");
    double k = 1e300;
    if (Lt > 0) k = std::min(k, 1.0 + prim_.max_guard_m / Lt);
    if (Lr > 0) k = std::min(k, 1.0 + prim_.max_guard_rad / Lr);
    plan_scale_ = k;
  }
  double Tt, tat, Tr, tar;
  trapezoid(Lt * plan_scale_, params_.max_speed_m_per_s, params_.max_accel_m_per_s2, &Tt, &tat);
  trapezoid(Lr * plan_scale_, params_.max_rot_speed_rad_per_s, params_.max_rot_accel_rad_per_s2, &Tr, &tar);
  plan_T_ = std::max({Tt, Tr, prim_.duration_s * plan_scale_});
  plan_ta_ = 0;
  auto accel_time = [&](double L, double a) {
    if (L <= 0 || plan_T_ <= 0) return 0.0;
    const double disc = std::max(0.0, plan_T_ * plan_T_ - 4 * L / a);
    return 0.5 * (plan_T_ - std::sqrt(disc));
  };
  plan_ta_ = std::max(accel_time(Lt * plan_scale_, params_.max_accel_m_per_s2),
                      accel_time(Lr * plan_scale_, params_.max_rot_accel_rad_per_s2));
  plan_ta_ = std::min(std::max(plan_ta_, 1e-6), 0.5 * plan_T_);
  timeout_ = p.timeout_s > 0 ? p.timeout_s : plan_T_ + 5.0;
  if (p.kind == PrimitiveKind::kGrasp) opening_cmd_ = std::max(0.0, p.gripper_opening_m);
  if (p.kind == PrimitiveKind::kRelease) {
    opening_cmd_ = p.gripper_opening_m > 0 ? std::min(p.gripper_opening_m, params_.gripper_max_opening_m)
                                           : params_.gripper_max_opening_m;
  }
  running_ = true;
  return "";
}

void HybridController::finish(Termination t, const std::string& message, const ControllerInput& in) {
  running_ = false;
  report_.termination = t;
  report_.message = message;
  report_.elapsed_s = t_;
  report_.X_WE = flange_in_world(in.q);
  report_.achieved_T = x_;
  report_.final_F_T = F_T_;
  report_.servo_saturated = saturated_;
}

void HybridController::trip(Termination termination, const std::string& message, const ControllerInput& in) {
  if (!running_) return;
  reacting_ = true;  // as check_safety's hold: the task coordinates stay where they are
  comply_ = false;
  finish(termination, message, in);
}

bool HybridController::track(const Pose& X_WE_target, double dt, std::string* why) {
  const Pose X_B6 = model_.kinematics.X_WB.inverse() * X_WE_target;
  Joints q = q_cmd_;
  for (int it = 0; it < 2; ++it) {
    const Vector6 e = robot::flange_pose_error(model_.kinematics, q, X_B6);
    if (e.norm() < 1e-12) break;
    const Matrix6 J = robot::jacobian(model_.kinematics, q, robot::JacobianPoint::kFlange);
    const double l2 = params_.dls_damping * params_.dls_damping;
    const Vector6 dq = J.transpose() * (J * J.transpose() + l2 * Matrix6::Identity()).ldlt().solve(e);
    q += dq;
  }
  if (!q.allFinite()) {
    *why = "the commanded pose is not finite";
    return false;
  }
  if (const auto v = robot::check_joint_limits(model_.kinematics, q)) {
    *why = v->message;
    return false;
  }
  if (robot::flange_pose_error(model_.kinematics, q, X_B6).head<3>().norm() > 0.01) {
    *why = "the commanded pose is out of reach (inverse kinematics residual > 10 mm)";
    return false;
  }
  qd_cmd_ = (q - q_cmd_) / dt;
  q_cmd_ = q;
  return true;
}

void HybridController::sense(const ControllerInput& in, const Pose& X_WS, double dt) {
  // Filtered wrench in T, its rate, flange acceleration in T.
  const Vector6 raw = wrench_in_T(in, X_WS);
  const double aw = params_.wrench_filter_s > 0 ? std::min(1.0, dt / params_.wrench_filter_s) : 1.0;
  F_T_ = have_prev_ ? Vector6(F_T_ + aw * (raw - F_T_)) : raw;
  const double rate = (F_T_.head<3>() - F_T_prev_.head<3>()).norm() / dt;
  force_rate_ = have_prev_ ? force_rate_ + std::min(1.0, dt / 0.01) * (rate - force_rate_) : 0.0;
  F_T_prev_ = F_T_;
  const Matrix6 J = robot::jacobian(model_.kinematics, in.q, robot::JacobianPoint::kFlange);
  const Vector6 t_B = J * in.qd;
  const Matrix3 R_TB = prim_.X_WT.linear().transpose() * model_.kinematics.X_WB.linear();
  Vector6 v_T;
  v_T.head<3>() = R_TB * t_B.head<3>();
  v_T.tail<3>() = R_TB * t_B.tail<3>();
  if (have_prev_) {
    const double aa = params_.accel_filter_s > 0 ? std::min(1.0, dt / params_.accel_filter_s) : 1.0;
    a_T_ += aa * ((v_T - v_T_prev_) / dt - a_T_);
  }
  v_T_prev_ = v_T;
  have_prev_ = true;
  for (int i = 0; i < 6; ++i) {
    if (std::abs(F_T_(i)) > std::abs(report_.peak_F_T(i))) report_.peak_F_T(i) = F_T_(i);
  }
}

HybridController::Admittance HybridController::admittance(const Pose& X_WS) const {
  Admittance a;
  a.k_t = params_.wrist_stiffness_N_per_m.mean();
  const double lever = (X_WS.translation() - p_WTo_now()).norm();
  a.k_r = params_.wrist_stiffness_Nm_per_rad.mean() + a.k_t * lever * lever;
  return a;
}

double HybridController::admittance_step(const Admittance& a, int i, double target,
                                         double dt) const {
  const double vmax = i < 3 ? params_.max_force_speed_m_per_s : params_.max_force_rot_speed_rad_per_s;
  const double v = std::clamp((target - F_T_(i)) / (a.stiffness(i) * params_.force_time_constant_s), -vmax, vmax);
  return v * dt;
}

void HybridController::check_safety(const ControllerInput& in, const Pose& X_WS) {
  // Low-level safety: always active.
  const Vector6 F_S_contact = contact_wrench_S(in, X_WS);
  const Vector3 f_S = F_S_contact.head<3>(), t_S = F_S_contact.tail<3>();
  std::string why;
  if (f_S.norm() > params_.max_force_N) {
    why = fmt("safety: |f| = %.1f N exceeds the limit %.1f N", f_S.norm(), params_.max_force_N);
  } else if (t_S.norm() > params_.max_torque_Nm) {
    why = fmt("safety: |tau| = %.2f N m exceeds the limit %.2f N m", t_S.norm(), params_.max_torque_Nm);
  } else if (running_ && prim_.kind == PrimitiveKind::kMove && !prim_.guards.any() &&
             unexpected_force_N() > params_.free_motion_force_N) {
    why = fmt("unexpected obstacle: force changed by %.1f N during a free-space Move (limit %.1f N)",
              unexpected_force_N(), params_.free_motion_force_N);
  }
  if (why.empty()) {
    const Joints e = (q_cmd_ - in.q).cwiseAbs();
    int j = 0;
    if (e.maxCoeff(&j) > params_.max_joint_error_rad) {
      why = "unexpected obstacle: joint " + std::to_string(j + 1) +
            fmt(" tracking error %.4f rad exceeds %.4f rad (excessive motor torque)", e(j),
                params_.max_joint_error_rad);
    }
  }
  if (!why.empty()) {
    comply_ = f_S.norm() > params_.comply_force_N || force_rate_ > params_.dynamic_force_rate_N_per_s;
    reacting_ = true;
    why += comply_ ? fmt("; large or dynamic (|f| %.1f N, df/dt %.0f N/s): complying", f_S.norm(), force_rate_)
                   : std::string("; small and static: holding position");
    finish(comply_ ? Termination::kSafetyComply : Termination::kSafetyHold, why, in);
  }
}

void HybridController::advance_task_coordinates(const Admittance& a, double dt) {
  if (reacting_) {
    if (comply_) {
      for (int i = 0; i < 6; ++i) x_(i) += admittance_step(a, i, 0.0, dt);
    }
    return;
  }
  if (running_) t_ += dt;
  const double s = profile(t_, plan_T_, plan_ta_, plan_scale_);
  for (int i = 0; i < 6; ++i) {
    if (prim_.selection.force[i]) {
      x_(i) += admittance_step(a, i, prim_.preload_T(i), dt);
    } else if (running_) {
      const double push = prim_.preload_T(i) / a.stiffness(i);  // P-axis preload (B.2)
      x_(i) = s * prim_.displacement_T(i) + push;
    }
    x_(i) += prim_.velocity_T(i) * dt;
  }
}

void HybridController::check_guards(const ControllerInput& in) {
  // Guards, filtered through S' (App. B.2).
  const Guards& g = prim_.guards;
  for (int i = 0; i < 6 && running_; ++i) {
    const bool F = prim_.selection.force[i];
    if (!F && g.force(i) != 0 && std::abs(F_T_(i)) >= std::abs(g.force(i))) {
      report_.guard_axis = i;
      finish(Termination::kGuard,
             std::string("guard ") + kAxis[i] + fmt(": %.3f reached %.3f", F_T_(i), std::abs(g.force(i))), in);
    } else if (F && g.position(i) != 0 && std::abs(x_(i) - x_start_(i)) >= std::abs(g.position(i))) {
      report_.guard_axis = i;
      finish(Termination::kGuard,
             std::string("guard ") + kDisp[i] + fmt(": %.4f reached %.4f", x_(i) - x_start_(i), std::abs(g.position(i))), in);
    } else if (F && g.acceleration(i) != 0 && std::abs(a_T_(i)) >= std::abs(g.acceleration(i))) {
      report_.guard_axis = i;
      finish(Termination::kGuard,
             std::string("guard ") + kAcc[i] + fmt(": %.3f reached %.3f", a_T_(i), std::abs(g.acceleration(i))), in);
    }
  }
}

void HybridController::check_completion(const ControllerInput& in) {
  switch (prim_.kind) {
    case PrimitiveKind::kGrasp:
      if (in.grasp_detected) {
        finish(Termination::kCompleted, "grasped", in);
      } else if (in.gripper_opening_m <= params_.grasp_min_opening_m) {
        finish(Termination::kGraspFailed,
               fmt("grasp failed: the fingers closed to %.4f m (limit %.4f m) without a grasp",
                   in.gripper_opening_m, params_.grasp_min_opening_m),
               in);
      }
      break;
    case PrimitiveKind::kRelease:
      if (in.gripper_opening_m >= opening_cmd_ - 0.002) finish(Termination::kCompleted, "released", in);
      break;
    case PrimitiveKind::kHold:
      finish(Termination::kCompleted, "holding", in);
      break;
    default:
      if (t_ >= plan_T_) {
        if (prim_.guards.any()) {
          finish(Termination::kGuardNotMet,
                 fmt("guard not met within max displacement (%.4f m, %.4f rad)",
                     plan_scale_ * prim_.displacement_T.head<3>().norm(),
                     plan_scale_ * prim_.displacement_T.tail<3>().norm()),
                 in);
        } else if ((q_cmd_ - in.q).cwiseAbs().maxCoeff() < 2e-3 || t_ >= plan_T_ + 0.5) {
          finish(Termination::kCompleted, "displacement reached", in);
        }
      }
      break;
  }
  if (running_ && t_ > timeout_) {
    finish(Termination::kTimeout, fmt("timeout after %.2f s (limit %.2f s)", t_, timeout_), in);
  }
}

void HybridController::cartesian_update(const ControllerInput& in, double dt) {
  const Pose X_WS = flange_in_world(in.q) * params_.X_ES;  // one FK for the sensor pose
  sense(in, X_WS, dt);
  // The wrist's admittance is taken before the task coordinates move (its lever is about the
  // task frame's origin now).
  const Admittance a = admittance(X_WS);
  if (!reacting_) check_safety(in, X_WS);
  advance_task_coordinates(a, dt);
  if (running_) check_guards(in);
  if (running_) check_completion(in);

  const Pose target = prim_.X_WT * exp_task(x_) * X_TE0_;
  std::string why;
  if (!track(target, dt, &why)) {
    qd_cmd_.setZero();
    if (running_ || reacting_) {
      reacting_ = false;
      comply_ = false;
      finish(Termination::kUnreachable, "unreachable: " + why, in);
    }
    // The servo keeps the last reachable command; x is recovered from it on the next start.
    return;
  }
  X_WEc_ = target;
}

void HybridController::stop(const std::string& why, const ControllerInput& in) {
  if (!running_) return;
  reacting_ = true;  // the task coordinates stay where they are: hold position
  comply_ = false;
  finish(Termination::kSafetyHold, why, in);
}

ControllerOutput HybridController::step(const ControllerInput& in, double dt_s) {
  ControllerOutput out;
  if (!(dt_s > 0) || !in.q.allFinite() || !in.qd.allFinite() || !in.F_S.allFinite()) {
    out.q_cmd = q_cmd_;
    out.termination = Termination::kRejected;
    return out;
  }
  cart_accum_ += dt_s;
  if (cart_accum_ >= 1.0 / params_.cartesian_hz - 1e-12) {
    cartesian_update(in, cart_accum_);
    cart_accum_ = 0;
  }
  const ServoResult s = servo_step(model_, params_.servo, in.q, in.qd, q_cmd_, qd_cmd_);
  saturated_ = saturated_ || s.saturated;
  out.tau = s.tau;
  out.q_cmd = q_cmd_;
  out.qd_cmd = qd_cmd_;
  out.gripper_opening_cmd_m = opening_cmd_;
  out.running = running_;
  out.termination = running_ ? Termination::kNone : report_.termination;
  return out;
}

}  // namespace teleprog::control
