#pragma once
// The master manipulator as a kinematic device (seed §4.3 "reindexing", §10.2): a workspace around
// a home pose, a singularity measure, position-mode servoing (backdriving) and the three
// reindexing schemes:
//  - manual: a clutch decouples the display while the operator repositions the master;
//  - drift-back: a continuous drift towards home whose speed grows exponentially with the
//    distance (translation) and twist angle (rotation) from home (§10.2);
//  - automatic: near a singularity or the workspace edge the device alerts, returns home on its
//    own (display decoupled) and signals that the operator may resume.
// Manual clutching is available under every scheme (the hybrid the seed settles on, §10.2).
// Frames: B master base, M master end effector; displacements of M are in M.

#include "operator_station/master/input.h"

#include <cstdint>
#include <functional>

namespace teleprog::master {

enum class ReindexScheme : std::uint8_t { manual, drift_back, automatic };
enum class DeviceState : std::uint8_t {
  tracking,   ///< coupled: operator motion goes to the slave, the slave's motion backdrives M
  clutched,   ///< manual reindexing: decoupled, the operator repositions M
  returning,  ///< automatic reindexing: decoupled, M servoes home
};
const char* to_string(DeviceState s);
const char* to_string(ReindexScheme s);

struct DeviceParams {
  Pose X_BM_home = Pose::Identity();
  bool spherical_workspace = false;       ///< sphere of radius_m, else box of half_extents_m
  Vector3 half_extents_m = Vector3(0.15, 0.15, 0.15);  ///< box about the home position
  double radius_m = 0.15;
  double max_twist_rad = 1.2;  ///< rotation range about home (a wrist-singularity surrogate)
  /// Singularity measure in [0, 1] (0 singular or at the edge): default
  /// min(workspace margin, 1 - twist/max_twist). Replace with a real device's (e.g. the
  /// manipulability of its Jacobian, normalised).
  std::function<double(const Pose& X_BM)> singularity_measure;
  ReindexScheme scheme = ReindexScheme::manual;
  double alert_measure = 0.15;  ///< automatic: alert and return when the measure drops below
  // drift-back: speed = v0 (exp(d / length) - 1), angular = w0 (exp(angle / angle_scale) - 1)
  double drift_v0_m_per_s = 0.002;
  double drift_length_m = 0.05;
  double drift_w0_rad_per_s = 0.02;
  double drift_angle_rad = 0.3;
  // automatic return
  double return_speed_m_per_s = 0.1;
  double return_angular_speed_rad_per_s = 1.0;
  /// @throws std::invalid_argument naming the field for non-positive sizes, speeds or scales.
  void validate() const;
};

struct DeviceUpdate {
  Displacement decoupled_M;  ///< motion of M not forwarded to the slave (drift or return)
  bool alert = false;        ///< automatic: approaching a singularity/edge, returning home
  bool resumed = false;      ///< automatic: home reached, the operator may proceed
  double measure = 1.0;      ///< singularity measure after the update
};

class MasterDevice {
 public:
  /// Starts at home, tracking. @throws std::invalid_argument from DeviceParams::validate.
  explicit MasterDevice(const DeviceParams& params);
  const DeviceParams& params() const { return params_; }
  const Pose& X_BM() const { return X_BM_; }
  DeviceState state() const { return state_; }
  bool coupled() const { return state_ == DeviceState::tracking; }

  /// Manual reindexing button: pressed decouples, released re-couples at the new pose.
  void set_clutch(bool pressed);
  /// The part of delta_M that keeps M inside the workspace and twist range (translation scaled
  /// back along its direction, rotation dropped when it would exceed the range).
  Displacement admissible(const Displacement& delta_M) const;
  /// Position-mode servo setpoint (backdriving): M follows the slave's achieved motion.
  void backdrive(const Displacement& delta_M);
  /// Clutched repositioning by the operator (clamped to the workspace).
  void move_decoupled(const Displacement& delta_M);
  /// Per-cycle reindexing (drift-back, automatic monitoring and return).
  DeviceUpdate update(double dt_s);

  double measure() const { return measure_at(X_BM_); }
  double measure_at(const Pose& X_BM) const;
  /// 1 at home, 0 on the workspace boundary, negative outside.
  double workspace_margin(const Pose& X_BM) const;

 private:
  Displacement toward_home(double max_step_m, double max_step_rad) const;
  DeviceParams params_;
  Pose X_BM_;
  DeviceState state_ = DeviceState::tracking;
};

}  // namespace teleprog::master
