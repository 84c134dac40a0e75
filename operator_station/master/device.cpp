#include "operator_station/master/device.h"

#include "common/geometry/rpy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::master {

const char* to_string(DeviceState s) {
  switch (s) {
    case DeviceState::tracking: return "tracking";
    case DeviceState::clutched: return "clutched";
    case DeviceState::returning: return "returning";
  }
  return "?";
}

const char* to_string(ReindexScheme s) {
  switch (s) {
    case ReindexScheme::manual: return "manual";
    case ReindexScheme::drift_back: return "drift_back";
    case ReindexScheme::automatic: return "automatic";
  }
  return "?";
}

namespace {
void positive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0) {
    throw std::invalid_argument(std::string("DeviceParams.") + field + ": must be finite and > 0, got " +
                                std::to_string(v));
  }
}
double twist_angle(const Pose& A, const Pose& B) { return geometry::rotation_angle(A, B); }
}  // namespace

void DeviceParams::validate() const {
  for (int i = 0; i < 3; ++i) positive(half_extents_m[i], "half_extents_m");
  positive(radius_m, "radius_m");
  positive(max_twist_rad, "max_twist_rad");
  positive(drift_v0_m_per_s, "drift_v0_m_per_s");
  positive(drift_length_m, "drift_length_m");
  positive(drift_w0_rad_per_s, "drift_w0_rad_per_s");
  positive(drift_angle_rad, "drift_angle_rad");
  positive(return_speed_m_per_s, "return_speed_m_per_s");
  positive(return_angular_speed_rad_per_s, "return_angular_speed_rad_per_s");
  if (!(alert_measure >= 0 && alert_measure < 1)) {
    throw std::invalid_argument("DeviceParams.alert_measure: must be in [0, 1), got " +
                                std::to_string(alert_measure));
  }
  if (!geometry::is_finite(X_BM_home)) throw std::invalid_argument("DeviceParams.X_BM_home: not finite");
}

MasterDevice::MasterDevice(const DeviceParams& params) : params_(params), X_BM_(params.X_BM_home) {
  params_.validate();
}

double MasterDevice::workspace_margin(const Pose& X_BM) const {
  const Vector3 d = X_BM.translation() - params_.X_BM_home.translation();
  if (params_.spherical_workspace) return 1.0 - d.norm() / params_.radius_m;
  return 1.0 - d.cwiseAbs().cwiseQuotient(params_.half_extents_m).maxCoeff();
}

double MasterDevice::measure_at(const Pose& X_BM) const {
  if (params_.singularity_measure) return params_.singularity_measure(X_BM);
  const double twist = 1.0 - twist_angle(params_.X_BM_home, X_BM) / params_.max_twist_rad;
  return std::clamp(std::min(workspace_margin(X_BM), twist), 0.0, 1.0);
}

Displacement MasterDevice::admissible(const Displacement& delta_M) const {
  Displacement d = delta_M;
  auto inside = [&](const Displacement& x) { return workspace_margin(geometry::apply(X_BM_, x)) >= 0; };
  if (!inside({d.t, Vector3::Zero()})) {
    double lo = 0, hi = 1;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (inside({mid * d.t, Vector3::Zero()}) ? lo : hi) = mid;
    }
    d.t *= lo;
  }
  const Pose X = geometry::apply(X_BM_, {Vector3::Zero(), d.r});
  if (twist_angle(params_.X_BM_home, X) > params_.max_twist_rad &&
      twist_angle(params_.X_BM_home, X) > twist_angle(params_.X_BM_home, X_BM_)) {
    d.r.setZero();
  }
  return d;
}

void MasterDevice::backdrive(const Displacement& delta_M) { X_BM_ = geometry::apply(X_BM_, delta_M); }

void MasterDevice::move_decoupled(const Displacement& delta_M) {
  X_BM_ = geometry::apply(X_BM_, admissible(delta_M));
}

void MasterDevice::set_clutch(bool pressed) {
  if (pressed && state_ == DeviceState::tracking) state_ = DeviceState::clutched;
  if (!pressed && state_ == DeviceState::clutched) state_ = DeviceState::tracking;
}

Displacement MasterDevice::toward_home(double max_step_m, double max_step_rad) const {
  const Pose rel = X_BM_.inverse() * params_.X_BM_home;  // home seen from M
  Displacement d;
  const Vector3 p = rel.translation();
  const double dist = p.norm();
  if (dist > 0) d.t = p * (std::min(dist, max_step_m) / dist);
  const Eigen::AngleAxisd aa(rel.linear());
  if (aa.angle() > 0) {
    const double a = std::min(aa.angle(), max_step_rad);
    d.r = geometry::matrix_to_rpy(Eigen::AngleAxisd(a, aa.axis()).toRotationMatrix());
  }
  // Translate first in M, then rotate: X * [R, t] puts the origin at X.p + X.R t (home when the
  // whole step is taken) and the orientation at X.R R.
  return d;
}

DeviceUpdate MasterDevice::update(double dt_s) {
  DeviceUpdate u;
  if (!(dt_s > 0) || !std::isfinite(dt_s)) {
    u.measure = measure();
    return u;
  }
  const DeviceParams& p = params_;
  if (state_ == DeviceState::tracking && p.scheme == ReindexScheme::drift_back) {
    const double dist = (X_BM_.translation() - p.X_BM_home.translation()).norm();
    const double angle = twist_angle(X_BM_, p.X_BM_home);
    const double v = p.drift_v0_m_per_s * (std::exp(dist / p.drift_length_m) - 1.0);
    const double w = p.drift_w0_rad_per_s * (std::exp(angle / p.drift_angle_rad) - 1.0);
    u.decoupled_M = toward_home(v * dt_s, w * dt_s);
    X_BM_ = geometry::apply(X_BM_, u.decoupled_M);
  } else if (state_ == DeviceState::tracking && p.scheme == ReindexScheme::automatic) {
    if (measure() < p.alert_measure) {
      state_ = DeviceState::returning;
      u.alert = true;
    }
  }
  if (state_ == DeviceState::returning) {
    u.decoupled_M = toward_home(p.return_speed_m_per_s * dt_s, p.return_angular_speed_rad_per_s * dt_s);
    X_BM_ = geometry::apply(X_BM_, u.decoupled_M);
    if (geometry::translation_distance(X_BM_, p.X_BM_home) < 1e-9 &&
        geometry::rotation_angle(X_BM_, p.X_BM_home) < 1e-9) {
      X_BM_ = p.X_BM_home;
      state_ = DeviceState::tracking;
      u.resumed = true;
    }
  }
  u.measure = measure();
  return u;
}

}  // namespace teleprog::master
