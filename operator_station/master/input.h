#pragma once
// Seed §4.3: the 6-DOF handle reading (f, τ) becomes an incremental displacement Δd = (t, r) of
// the handle through deadband, gain, smoothing and saturation; the handle displacement maps to
// the master's end-effector frame and, scaled, to the slave's end-effector frame E.
//
// Frames: H handle (sensor) frame, M master end-effector (the seed's T6_m), E slave end effector.
// Displacements are expressed in the frame that moves (geometry::Displacement).

#include "common/geometry/displacement.h"

namespace teleprog::master {

using geometry::Displacement;
using geometry::Matrix3;
using geometry::Pose;
using geometry::Vector3;

/// Force [N] and torque [N m] read at the handle, in H.
struct Wrench {
  Vector3 f = Vector3::Zero();
  Vector3 tau = Vector3::Zero();
};

struct InputParams {
  double force_deadband_N = 0.5;     ///< |f| below this gives no motion (radial, continuous)
  double torque_deadband_Nm = 0.02;  ///< |τ| below this gives no rotation
  double translation_gain_m_per_s_per_N = 0.01;     ///< handle speed per newton beyond deadband
  double rotation_gain_rad_per_s_per_Nm = 1.0;      ///< handle angular speed per N m
  double smoothing_time_constant_s = 0.05;  ///< first-order low-pass on the rates (0: none)
  double max_speed_m_per_s = 0.1;           ///< saturation of |t| / dt
  double max_angular_speed_rad_per_s = 1.0; ///< saturation of |r| / dt
  /// @throws std::invalid_argument naming the field when a value is negative or not finite.
  void validate() const;
};

/// The (f, τ) -> Δd_H filter chain. A plain object; step() is called once per Cartesian cycle.
class InputPipeline {
 public:
  /// @throws std::invalid_argument from InputParams::validate.
  explicit InputPipeline(const InputParams& params = {});
  const InputParams& params() const { return params_; }
  /// One cycle of length dt_s > 0: deadband -> gain (rates) -> low-pass -> saturation ->
  /// integration over dt. The rotation is returned as RPY parameters (exact conversion of the
  /// rotation vector ω dt). Non-finite readings or dt give a zero displacement and reset the
  /// smoother.
  Displacement step(const Wrench& w_H, double dt_s);
  void reset();

 private:
  InputParams params_;
  Vector3 v_ = Vector3::Zero(), w_ = Vector3::Zero();  // smoothed rates in H
};

/// Radial deadband: x scaled so |x| shrinks by `band` (0 inside the band).
Vector3 deadband(const Vector3& x, double band);
/// Norm clamp.
Vector3 saturate(const Vector3& x, double max_norm);

/// Handle -> master end-effector: the same rigid motion seen from M, with H fixed on M at X_MH:
/// Δd_M = from_pose(X_MH * to_pose(Δd_H) * X_MH^-1).
Displacement handle_to_end_effector(const Displacement& delta_H, const Pose& X_MH);
Displacement end_effector_to_handle(const Displacement& delta_M, const Pose& X_MH);

/// Master -> slave correspondence (§4.3): handle axes map to E's axes through R_EH and
/// translations scale by `translation_scale` (slave metres per master metre); rotations do not.
/// The map [R, p] -> [R, s p] is a group homomorphism, so poses accumulated step by step on
/// both sides stay in exact correspondence.
struct WorkspaceScaling {
  double translation_scale = 1.0;
  Matrix3 R_EH = Matrix3::Identity();
  Displacement to_slave(const Displacement& delta_H) const;
  Displacement to_master(const Displacement& delta_E) const;
};

}  // namespace teleprog::master
