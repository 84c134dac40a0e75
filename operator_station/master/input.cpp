#include "operator_station/master/input.h"

#include "common/geometry/rpy.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::master {

namespace {
void check(double v, const char* field) {
  if (!std::isfinite(v) || v < 0) {
    throw std::invalid_argument(std::string("InputParams.") + field + ": must be finite and >= 0, got " +
                                std::to_string(v));
  }
}
Vector3 rpy_of_rotation_vector(const Vector3& w) {
  const double a = w.norm();
  if (a == 0.0) return Vector3::Zero();
  return geometry::matrix_to_rpy(Eigen::AngleAxisd(a, w / a).toRotationMatrix());
}
}  // namespace

void InputParams::validate() const {
  check(force_deadband_N, "force_deadband_N");
  check(torque_deadband_Nm, "torque_deadband_Nm");
  check(translation_gain_m_per_s_per_N, "translation_gain_m_per_s_per_N");
  check(rotation_gain_rad_per_s_per_Nm, "rotation_gain_rad_per_s_per_Nm");
  check(smoothing_time_constant_s, "smoothing_time_constant_s");
  check(max_speed_m_per_s, "max_speed_m_per_s");
  check(max_angular_speed_rad_per_s, "max_angular_speed_rad_per_s");
}

InputPipeline::InputPipeline(const InputParams& params) : params_(params) { params_.validate(); }

void InputPipeline::reset() {
  v_.setZero();
  w_.setZero();
}

Vector3 deadband(const Vector3& x, double band) {
  const double n = x.norm();
  if (n <= band) return Vector3::Zero();
  return x * ((n - band) / n);
}

Vector3 saturate(const Vector3& x, double max_norm) {
  const double n = x.norm();
  return n > max_norm ? Vector3(x * (max_norm / n)) : x;
}

Displacement InputPipeline::step(const Wrench& w_H, double dt_s) {
  if (!w_H.f.allFinite() || !w_H.tau.allFinite() || !std::isfinite(dt_s) || dt_s <= 0) {
    reset();
    return {};
  }
  const Vector3 v_raw = params_.translation_gain_m_per_s_per_N * deadband(w_H.f, params_.force_deadband_N);
  const Vector3 w_raw = params_.rotation_gain_rad_per_s_per_Nm * deadband(w_H.tau, params_.torque_deadband_Nm);
  const double tc = params_.smoothing_time_constant_s;
  const double a = tc > 0 ? 1.0 - std::exp(-dt_s / tc) : 1.0;  // exact first-order hold
  v_ += a * (v_raw - v_);
  w_ += a * (w_raw - w_);
  const Vector3 v = saturate(v_, params_.max_speed_m_per_s);
  const Vector3 w = saturate(w_, params_.max_angular_speed_rad_per_s);
  return {v * dt_s, rpy_of_rotation_vector(w * dt_s)};
}

Displacement handle_to_end_effector(const Displacement& delta_H, const Pose& X_MH) {
  return geometry::from_pose(X_MH * geometry::to_pose(delta_H) * X_MH.inverse());
}

Displacement end_effector_to_handle(const Displacement& delta_M, const Pose& X_MH) {
  return geometry::from_pose(X_MH.inverse() * geometry::to_pose(delta_M) * X_MH);
}

Displacement WorkspaceScaling::to_slave(const Displacement& delta_H) const {
  const Vector3 r = delta_H.r.isZero(0.0) ? Vector3::Zero() : geometry::map_rpy(R_EH.transpose(), delta_H.r);
  return {translation_scale * (R_EH * delta_H.t), r};
}

Displacement WorkspaceScaling::to_master(const Displacement& delta_E) const {
  const Vector3 r = delta_E.r.isZero(0.0) ? Vector3::Zero() : geometry::map_rpy(R_EH, delta_E.r);
  return {(R_EH.transpose() * delta_E.t) / translation_scale, r};
}

}  // namespace teleprog::master
