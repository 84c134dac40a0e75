#include "operator_station/master/haptics.h"

#include <algorithm>
#include <cmath>

namespace teleprog::master {

Wrench coupling_wrench(const Pose& X_AH_commanded, const Pose& X_AH_proxy, const CouplingParams& p) {
  Wrench w;
  w.f = saturate(p.k_translation_N_per_m * (X_AH_proxy.translation() - X_AH_commanded.translation()),
                 p.max_force_N);
  const Eigen::AngleAxisd aa(X_AH_proxy.linear() * X_AH_commanded.linear().transpose());
  w.tau = saturate(p.k_rotation_Nm_per_rad * aa.angle() * aa.axis(), p.max_torque_Nm);
  return w;
}

Vector3 baseline_force(RepulsionLaw law, double d_m, const Vector3& v_W, const RepulsionParams& p) {
  const double n = v_W.norm();
  if (!(n > 0) || !std::isfinite(d_m) || d_m >= p.activation_distance_m) return Vector3::Zero();
  const double d = std::max(d_m, p.min_distance_m);
  const double mag = law == RepulsionLaw::inverse_linear ? p.gain / d : p.gain / (d * d);
  return -std::min(mag, p.max_force_N) * (v_W / n);
}

}  // namespace teleprog::master
