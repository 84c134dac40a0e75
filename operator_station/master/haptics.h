#pragma once
// Rendered constraint force (§4.4, §6.3.3) and the seed's baseline repulsion laws (Eq. 31).
//
// The master follows the filtered motion, so the operator feels constraints as resistance. For
// display and for force-capable devices the resistance is rendered as a virtual coupling: a
// spring (and optional damper) from the handle pose the operator commanded to the proxy pose the
// filtered slave achieved (as god-object rendering does). With a force-sensing, backdriven
// master (the seed's) the commanded pose is "last proxy pose plus this cycle's raw Δd"; with an
// impedance device it is the device's measured pose.

#include "operator_station/master/input.h"

namespace teleprog::master {

struct CouplingParams {
  double k_translation_N_per_m = 2000.0;
  double k_rotation_Nm_per_rad = 20.0;
  double max_force_N = 20.0;   ///< saturation (device limits)
  double max_torque_Nm = 1.0;
};

/// Wrench on the handle, in the frame A both poses are given in: f = k_t (p_proxy - p_cmd),
/// τ = k_r θ k with θ k the rotation vector of R_proxy R_cmd^T; both saturated by norm.
Wrench coupling_wrench(const Pose& X_AH_commanded, const Pose& X_AH_proxy, const CouplingParams& p);

enum class RepulsionLaw : std::uint8_t { inverse_linear, inverse_square };

struct RepulsionParams {
  double gain = 1e-3;                  ///< N m (inverse_linear) or N m² (inverse_square)
  double activation_distance_m = 0.01; ///< the law acts only below this distance
  double min_distance_m = 1e-4;        ///< d is clamped here (the world's ε) to stay finite
  double max_force_N = 20.0;
};

/// Eq. 31: f = -(gain / d) v or f = -(gain / d²) v, v the unit vector along the shortest
/// distance from MO towards the obstacle, active for d below the activation distance; zero
/// otherwise or for a zero v.
Vector3 baseline_force(RepulsionLaw law, double d_m, const Vector3& v_W, const RepulsionParams& p);

}  // namespace teleprog::master
