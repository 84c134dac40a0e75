#pragma once
// The joint servo of seed §10.1 ("PD control loop + gravity feedforward", 500 Hz there; here at the
// servo rate, >= 500 Hz): tau = Kp (q_cmd - q) + Kd (qd_cmd - qd) + g(q), clamped to the joint
// torque limits. The gains follow a natural frequency and damping ratio per joint, scaled by the
// diagonal of the joint-space inertia M(q) (so each joint has roughly the same bandwidth).
// Units: rad, rad/s, N m.

#include "remote_workcell/control/dynamics.h"

namespace teleprog::control {

struct ServoGains {
  double natural_frequency_rad_s = 60.0;
  double damping_ratio = 1.0;
  /// Per-joint torque limits [N m] (PUMA 560 joint-side peaks, Corke 1996).
  Joints max_torque_Nm = (Joints() << 97.6, 186.4, 89.4, 24.2, 20.1, 21.3).finished();
  bool gravity_feedforward = true;
};

struct ServoResult {
  Joints tau = Joints::Zero();
  Joints kp = Joints::Zero();   ///< the gains used [N m / rad]
  Joints kd = Joints::Zero();   ///< [N m s / rad]
  bool saturated = false;       ///< some joint hit its torque limit
};

/// One servo step. Preconditions: finite inputs (non-finite ones give tau = 0 and saturated).
ServoResult servo_step(const DynamicModel& model, const ServoGains& gains, const Joints& q,
                       const Joints& qd, const Joints& q_cmd, const Joints& qd_cmd);

}  // namespace teleprog::control
