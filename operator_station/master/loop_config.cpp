#include "operator_station/master/loop_config.h"

#include <cmath>
#include <limits>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

namespace teleprog::master {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o << std::setprecision(12) << v;
  return o.str();
}

// The child `key` when present, checked to lie in [lo, hi] (lo excluded when open_lo).
void read(const config::Node& n, const char* key, double& value, double lo, double hi, bool open_lo = false) {
  if (!n.has(key)) return;
  const config::Node child = n[key];
  const double v = child.as<double>();
  const bool below = open_lo ? !(v > lo) : !(v >= lo);
  if (below || v > hi) {
    child.fail(std::string("must be ") + (open_lo ? "> " : ">= ") + num(lo) +
               (std::isinf(hi) ? "" : " and <= " + num(hi)) + ", got " + num(v));
  }
  value = v;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

void read_filter(const config::Node& n, filter::FilterParams& f) {
  n.check_keys({"surface_tension_m", "pivot_threshold_rad", "max_pivot_step_rad", "parallel_tolerance_rad",
                "alpha_min_rad", "push_enter_m", "push_exit_m"});
  read(n, "surface_tension_m", f.surface_tension_m, 0, kInf);
  read(n, "pivot_threshold_rad", f.pivot_threshold_rad, 0, kInf);
  read(n, "max_pivot_step_rad", f.max_pivot_step_rad, 0, 3.14159265358979323846, true);
  read(n, "parallel_tolerance_rad", f.parallel_tolerance_rad, 0, 1.5707963267948966, true);
  // alpha_min_rad: negative means atan(mu) (the seed's choice), else in [0, pi/2).
  if (n.has("alpha_min_rad")) {
    const double a = n["alpha_min_rad"].as<double>();
    if (a >= 1.5707963267948966) {
      n["alpha_min_rad"].fail("must be < pi/2 (or negative for atan(mu)), got " + num(a));
    }
    f.alpha_min_rad = a;
  }
  read(n, "push_enter_m", f.push_enter_m, 0, kInf, true);
  read(n, "push_exit_m", f.push_exit_m, 0, kInf, true);
}

void read_input(const config::Node& n, InputParams& in) {
  n.check_keys({"force_deadband_N", "torque_deadband_Nm", "translation_gain_m_per_s_per_N",
                "rotation_gain_rad_per_s_per_Nm", "smoothing_time_constant_s", "max_speed_m_per_s",
                "max_angular_speed_rad_per_s"});
  read(n, "force_deadband_N", in.force_deadband_N, 0, kInf);
  read(n, "torque_deadband_Nm", in.torque_deadband_Nm, 0, kInf);
  read(n, "translation_gain_m_per_s_per_N", in.translation_gain_m_per_s_per_N, 0, kInf, true);
  read(n, "rotation_gain_rad_per_s_per_Nm", in.rotation_gain_rad_per_s_per_Nm, 0, kInf, true);
  read(n, "smoothing_time_constant_s", in.smoothing_time_constant_s, 0, kInf);
  read(n, "max_speed_m_per_s", in.max_speed_m_per_s, 0, kInf, true);
  read(n, "max_angular_speed_rad_per_s", in.max_angular_speed_rad_per_s, 0, kInf, true);
}

void read_device(const config::Node& n, DeviceParams& d) {
  n.check_keys({"half_extents_m", "radius_m", "spherical_workspace", "max_twist_rad", "reindex",
                "alert_measure"});
  if (n.has("half_extents_m")) {
    const Eigen::Vector3d h = n["half_extents_m"].as<Eigen::Vector3d>();
    if (!(h.minCoeff() > 0)) n["half_extents_m"].fail("every half extent must be > 0");
    d.half_extents_m = h;
  }
  read(n, "radius_m", d.radius_m, 0, kInf, true);
  d.spherical_workspace = n.optional<bool>("spherical_workspace", d.spherical_workspace);
  read(n, "max_twist_rad", d.max_twist_rad, 0, 3.14159265358979323846, true);
  read(n, "alert_measure", d.alert_measure, 0, 1);
  if (n.has("reindex")) {
    const std::string s = n["reindex"].as<std::string>();
    if (s == "manual") d.scheme = ReindexScheme::manual;
    else if (s == "drift_back") d.scheme = ReindexScheme::drift_back;
    else if (s == "automatic") d.scheme = ReindexScheme::automatic;
    else n["reindex"].fail("expected one of manual, drift_back, automatic, got '" + s + "'");
  }
}

void read_coupling(const config::Node& n, CouplingParams& c) {
  n.check_keys({"k_translation_N_per_m", "k_rotation_Nm_per_rad", "max_force_N", "max_torque_Nm"});
  read(n, "k_translation_N_per_m", c.k_translation_N_per_m, 0, kInf);
  read(n, "k_rotation_Nm_per_rad", c.k_rotation_Nm_per_rad, 0, kInf);
  read(n, "max_force_N", c.max_force_N, 0, kInf);
  read(n, "max_torque_Nm", c.max_torque_Nm, 0, kInf);
}

}  // namespace

LoopParams load_loop_params(const config::Node& station, LoopParams base) {
  station.check_keys({"filter", "input", "scaling", "device", "coupling"});
  if (station.has("filter")) read_filter(station["filter"], base.filter);
  if (station.has("input")) read_input(station["input"], base.input);
  if (station.has("scaling")) {
    const config::Node s = station["scaling"];
    s.check_keys({"translation_scale"});
    read(s, "translation_scale", base.scaling.translation_scale, 0, kInf, true);
  }
  if (station.has("device")) read_device(station["device"], base.device);
  if (station.has("coupling")) read_coupling(station["coupling"], base.coupling);
  try {
    base.input.validate();
    base.device.validate();
  } catch (const std::invalid_argument& e) {
    station.fail(e.what());
  }
  return base;
}

}  // namespace teleprog::master
