#include "remote_workcell/control/servo.h"

#include <algorithm>

namespace teleprog::control {

ServoResult servo_step(const DynamicModel& model, const ServoGains& gains, const Joints& q,
                       const Joints& qd, const Joints& q_cmd, const Joints& qd_cmd) {
  ServoResult r;
  if (!q.allFinite() || !qd.allFinite() || !q_cmd.allFinite() || !qd_cmd.allFinite()) {
    r.saturated = true;
    return r;
  }
  const geometry::Matrix6 M = mass_matrix(model, q);
  const double w = gains.natural_frequency_rad_s;
  for (int i = 0; i < 6; ++i) {
    r.kp(i) = M(i, i) * w * w;
    r.kd(i) = 2.0 * gains.damping_ratio * M(i, i) * w;
  }
  r.tau = r.kp.cwiseProduct(q_cmd - q) + r.kd.cwiseProduct(qd_cmd - qd);
  if (gains.gravity_feedforward) r.tau += gravity_torque(model, q);
  for (int i = 0; i < 6; ++i) {
    const double lim = gains.max_torque_Nm(i);
    if (std::abs(r.tau(i)) > lim) {
      r.tau(i) = std::clamp(r.tau(i), -lim, lim);
      r.saturated = true;
    }
  }
  return r;
}

}  // namespace teleprog::control
