#pragma once
// Hybrid force/position control in a task frame T (seed §8.1-8.4, App. B.2-B.4, §4.8, §10.1),
// as a plain step function over plain structs. The interpreter (later) maps the command language
// onto motion primitives:
//   Move (p, o)            -> kMove   (guarded when any guard is set)
//   Slide (p)              -> kSlide  (needs an F axis with a non-zero preload)
//   Pivot (f1, f2; l; o)   -> kPivot  (rotation about T's origin, i.e. the contact point)
//   Grasp / Release        -> kGrasp / kRelease
// with AssignMode -> selection, Force -> preload_T, Velocity -> velocity_T, Time -> duration_s,
// GuardPosition/GuardForce/GuardAcceleration -> guards, Tolerance -> max_guard_m/rad.
//
// Structure (compliant-wrist hybrid control, Xu & Paul 1989): the arm is a stiff joint position
// servo (servo.h: PD + gravity feed-forward); the controller moves the commanded flange pose.
// In T the commanded pose is X_TEc = Exp(x) * X_TE0, x = (translation, rotation vector) in T
// (rotations are about T's origin). Position-controlled (P) axes follow a trapezoidal profile of
// the commanded displacement; force-controlled (F) axes integrate the force error through the
// wrist's compliance (admittance  dx_i/dt = (F_des_i - F_i) / (k_i * tau_f)), towards the
// preload; a preload on a P axis becomes a feed-forward offset (pushing, App. B.2).
//
// Wrenches: F = (f, tau) is the wrench the TOOL EXERTS on the environment (the sim's F/T
// convention), expressed in T and taken about T's origin (so a Pivot's torque guard reads the
// torque about the contact point; App. C shows the jump is the same at the sensor).
// Guards are filtered through S' (App. B.2): force guards act on P axes only, position and
// acceleration guards on F axes only; a guard fires when |component| >= |value| (0 = no guard).
// Low-level safety limits are always active. On an unexpected force (§4.8): small and static ->
// hold the commanded pose; large (> comply_force_N) or dynamic (|df/dt| > rate) -> comply (every
// axis in force control towards zero wrench) to limit damage. step() never throws.

#include "common/robot/geometry.h"
#include "common/robot/robot_model.h"
#include "common/scenario/scenario.h"
#include "remote_workcell/control/dynamics.h"
#include "remote_workcell/control/servo.h"

#include <array>
#include <string>

namespace teleprog::control {

using geometry::Pose;
using geometry::Vector3;
using geometry::Vector6;

/// The selection matrix S of AssignMode: force[i] is true for an F axis (x, y, z, rx, ry, rz in T).
struct Selection {
  std::array<bool, 6> force{};
  static Selection all_position() { return Selection{}; }
  /// From a string of six 'P'/'F' letters, e.g. "PPFFPP". Invalid letters count as P.
  static Selection from_string(const std::string& pf);
  bool any_force() const;
  std::string to_string() const;
};

struct Guards {
  Vector6 force = Vector6::Zero();         ///< (f [N], tau [N m]) in T about T's origin
  Vector6 position = Vector6::Zero();      ///< (p [m], o [rad]) displacement since the start
  Vector6 acceleration = Vector6::Zero();  ///< (a [m/s^2], alpha [rad/s^2])
  bool any() const;
};

enum class PrimitiveKind { kHold, kMove, kSlide, kPivot, kGrasp, kRelease };
const char* to_string(PrimitiveKind kind);

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kHold;
  Pose X_WT = Pose::Identity();            ///< task frame, fixed in W during the primitive
  Selection selection;
  Vector6 preload_T = Vector6::Zero();     ///< Force (f, tau): wrench to exert, in T
  Vector6 velocity_T = Vector6::Zero();    ///< Velocity preload (v, w) in T
  Vector6 displacement_T = Vector6::Zero();  ///< Move (p, o) / Slide (p, 0) / Pivot (0, o), in T
  double duration_s = 0.0;                 ///< Time; 0: computed from the rate limits
  Guards guards;
  double max_guard_m = -1.0;               ///< extra travel past the displacement; < 0: default
  double max_guard_rad = -1.0;
  double pivot_dim_m = 0.0;                ///< Pivot <dim> (critical edge length), informative
  double gripper_opening_m = 0.0;          ///< Grasp: closing target; Release: opening [m]
  double timeout_s = 0.0;                  ///< 0: a default from the motion's duration
};

enum class Termination {
  kNone,            ///< still running (or idle)
  kCompleted,       ///< the motion reached its displacement (or the grasp / release finished)
  kGuard,           ///< a guard fired (the success of a guarded motion)
  kGuardNotMet,     ///< "guard not met within max displacement" (§8.4.1)
  kSafetyHold,      ///< unexpected small static force: holding position (§4.8)
  kSafetyComply,    ///< unexpected large or dynamic force: complying (§4.8)
  kUnreachable,     ///< the commanded pose left the joint limits or the workspace
  kGraspFailed,     ///< nothing between the fingers
  kTimeout,
  kRejected,        ///< inconsistent primitive (e.g. Slide without a force-controlled preload)
};
const char* to_string(Termination t);
/// True for kCompleted and kGuard.
bool succeeded(Termination t);

struct ControllerParams {
  ServoGains servo;
  double cartesian_hz = 1000.0;           ///< hybrid controller rate (<= the step rate)
  // Motion defaults (App. B.2 Time 0 / default velocities, B.5 tolerances).
  // (each default is the scenario schema's, common/scenario/scenario.h: one place)
  double max_speed_m_per_s = scenario::MotionDefaults{}.max_speed_m_per_s;
  double max_accel_m_per_s2 = scenario::MotionDefaults{}.max_accel_m_per_s2;
  double max_rot_speed_rad_per_s = scenario::MotionDefaults{}.max_rot_speed_rad_per_s;
  double max_rot_accel_rad_per_s2 = scenario::MotionDefaults{}.max_rot_accel_rad_per_s2;
  double max_guard_m = scenario::MotionDefaults{}.max_guard_m;
  double max_guard_rad = scenario::MotionDefaults{}.max_guard_rad;
  // Force control through the compliant wrist.
  Vector3 wrist_stiffness_N_per_m = scenario::WristParams{}.stiffness_N_per_m;
  Vector3 wrist_stiffness_Nm_per_rad = scenario::WristParams{}.stiffness_Nm_per_rad;
  Pose X_ES = scenario::WristParams{}.X_ES;  ///< sensor in flange
  Vector3 gravity_W{0.0, 0.0, -9.81};  ///< [m/s^2] for the payload compensation (set_payload)
  double force_time_constant_s = 0.05;    ///< tau_f of the admittance loop
  double max_force_speed_m_per_s = 0.05;  ///< speed limit of force-controlled axes
  double max_force_rot_speed_rad_per_s = 0.3;
  double wrench_filter_s = 0.005;         ///< first-order low-pass on the F/T reading
  double accel_filter_s = 0.01;
  // Safety (always active).
  double max_force_N = scenario::SafetyLimits{}.max_force_N;
  double max_torque_Nm = scenario::SafetyLimits{}.max_torque_Nm;
  double free_motion_force_N = scenario::SafetyLimits{}.free_motion_force_N;  ///< change of |f| during an unguarded Move
  double comply_force_N = scenario::SafetyLimits{}.comply_force_N;
  double dynamic_force_rate_N_per_s = scenario::SafetyLimits{}.dynamic_force_rate_N_per_s;
  /// Joint tracking error beyond which a collision of the ARM (invisible to the wrist sensor) is
  /// assumed: "excessive or premature motor torques" (§4.9).
  double max_joint_error_rad = 0.01;
  // Gripper.
  double grasp_min_opening_m = 0.002;     ///< closed this far with nothing detected: failed
  double release_margin_m = 0.01;         ///< Release opens to at least object width + this
  double gripper_max_opening_m = robot::GripperParams{}.max_opening_m;
  double dls_damping = 0.01;
};

struct ControllerInput {
  Joints q = Joints::Zero();
  Joints qd = Joints::Zero();
  Vector6 F_S = Vector6::Zero();  ///< F/T reading at S, in S (tool on environment)
  double gripper_opening_m = 0.0;
  bool grasp_detected = false;
};

struct ControllerOutput {
  Joints tau = Joints::Zero();     ///< joint torques to apply [N m]
  Joints q_cmd = Joints::Zero();   ///< joint setpoint of the servo
  Joints qd_cmd = Joints::Zero();
  double gripper_opening_cmd_m = 0.0;
  Termination termination = Termination::kNone;
  bool running = false;
};

struct Report {
  PrimitiveKind kind = PrimitiveKind::kHold;
  Termination termination = Termination::kNone;
  std::string message;             ///< human-readable cause (e.g. "guard f_z: -5.02 N >= 5 N")
  int guard_axis = -1;             ///< 0..5 for a force/position/acceleration guard
  double elapsed_s = 0.0;
  Pose X_WE = Pose::Identity();    ///< achieved flange pose (measured)
  Vector6 achieved_T = Vector6::Zero();  ///< commanded task coordinates x at the end
  Vector6 peak_F_T = Vector6::Zero();    ///< largest |component| seen (signed), in T
  Vector6 final_F_T = Vector6::Zero();
  bool servo_saturated = false;
};

class HybridController {
 public:
  /// @throws std::invalid_argument for non-positive rates or limits.
  HybridController(const DynamicModel& model, const ControllerParams& params);

  /// Starts holding the current configuration (call once before the first step).
  void reset(const ControllerInput& in);
  /// Takes the current F/T reading as the sensor's zero (e.g. after a grasp, so the payload's
  /// weight does not count as contact force). Every later F_S is read as F_S - bias.
  void tare(const ControllerInput& in) { bias_S_ = in.F_S; }
  const Vector6& bias_S() const { return bias_S_; }
  /// A held payload whose weight the F/T reading compensates at every orientation (a fixed tare
  /// is only right at the orientation it was taken): mass [kg] and its centre of mass in the
  /// sensor frame S [m]. mass 0 clears it. The reading's convention is the sensor's: minus the
  /// external wrench on the tool, about S, in S axes. @throws std::invalid_argument on a
  /// negative or non-finite value.
  void set_payload(double mass_kg, const Vector3& p_SoCm_S);
  double payload_mass_kg() const { return payload_mass_kg_; }
  /// What the payload's weight adds to the reading at q (in S, about S).
  Vector6 payload_reading_S(const Joints& q) const;
  /// Starts a primitive from the current commanded state. Returns "" when accepted, else why it
  /// was rejected (the report then holds kRejected); never throws.
  std::string start(const Primitive& primitive, const ControllerInput& in);
  /// Stops the running primitive and holds position where the robot is, as a safety hold whose
  /// report says `why` (e.g. the workcell lost its link to the station). No-op when idle.
  void stop(const std::string& why, const ControllerInput& in);
  /// One control step of dt_s (the servo rate). Never throws.
  ControllerOutput step(const ControllerInput& in, double dt_s);

  bool running() const { return running_; }
  const Report& report() const { return report_; }
  /// Time the running (or last) primitive has advanced along its plan [s], and the plan's length
  /// [s] (a guarded motion's includes its overtravel).
  double elapsed_s() const { return t_; }
  double planned_s() const { return plan_T_; }
  /// Stops the running primitive as a small static safety trip does (the commanded pose is held)
  /// and reports `termination` with `message`: the fault injector's obstacle that the physics
  /// does not have. No effect when nothing runs.
  void trip(Termination termination, const std::string& message, const ControllerInput& in);
  /// Measured wrench of the last step in T (about T's origin), filtered.
  const Vector6& wrench_T() const { return F_T_; }
  /// The current commanded flange pose.
  const Pose& commanded_X_WE() const { return X_WEc_; }
  const Primitive& primitive() const { return prim_; }
  /// Flange pose of a joint vector in W (the model's FK with X_WB).
  Pose flange_in_world(const Joints& q) const;

 private:
  void finish(Termination t, const std::string& message, const ControllerInput& in);
  /// The wrist's stiffness per task axis for the admittance of F axes [N/m, N m/rad]: k_r adds
  /// k_t * lever^2 for rotations about T's origin at `lever` from the sensor.
  struct Admittance {
    double k_t = 0.0, k_r = 0.0;
    double stiffness(int i) const { return i < 3 ? k_t : k_r; }
  };
  void cartesian_update(const ControllerInput& in, double dt);
  // The steps of cartesian_update, in order.
  void sense(const ControllerInput& in, const Pose& X_WS, double dt);
  Admittance admittance(const Pose& X_WS) const;
  double admittance_step(const Admittance& a, int i, double target, double dt) const;
  void check_safety(const ControllerInput& in, const Pose& X_WS);
  void advance_task_coordinates(const Admittance& a, double dt);
  void check_guards(const ControllerInput& in);
  void check_completion(const ControllerInput& in);
  bool track(const Pose& X_WE_target, double dt, std::string* why);
  Vector6 wrench_in_T(const ControllerInput& in) const;
  /// The same with the sensor pose X_WS of in.q already computed (one FK per control step).
  Vector6 wrench_in_T(const ControllerInput& in, const Pose& X_WS) const;
  /// The reading less the bias and the payload's weight: the contact wrench in S, about S.
  Vector6 contact_wrench_S(const ControllerInput& in, const Pose& X_WS) const;
  Vector6 payload_reading_S(const Pose& X_WS) const;
  /// The task frame's origin now: X_WT's origin carried along by the commanded translation on
  /// the position-controlled axes, so that moments are taken about the point that slides with
  /// the hand (the contact point of a slide), not about where the slide began.
  Vector3 p_WTo_now() const;
  double unexpected_force_N() const;

  DynamicModel model_;
  ControllerParams params_;
  Primitive prim_;
  Report report_;
  bool running_ = false;
  bool reacting_ = false;          // in a safety hold/comply after a trip
  bool comply_ = false;
  Joints q_cmd_ = Joints::Zero();
  Joints qd_cmd_ = Joints::Zero();
  Pose X_WEc_ = Pose::Identity();
  Pose X_TE0_ = Pose::Identity();
  Vector6 x_ = Vector6::Zero();    // task coordinates of the commanded pose
  Vector6 x_start_ = Vector6::Zero();
  Vector6 bias_S_ = Vector6::Zero();
  double payload_mass_kg_ = 0.0;
  Vector3 p_SoCm_S_ = Vector3::Zero();
  Vector6 F_T_ = Vector6::Zero();
  Vector6 F_T_prev_ = Vector6::Zero();
  Vector6 F_start_ = Vector6::Zero();
  double force_rate_ = 0.0;
  Vector6 v_T_prev_ = Vector6::Zero();
  Vector6 a_T_ = Vector6::Zero();
  bool have_prev_ = false;
  double t_ = 0.0;
  double cart_accum_ = 0.0;
  double plan_T_ = 0.0, plan_ta_ = 0.0, plan_scale_ = 1.0;  // trapezoid over s in [0, scale]
  double opening_cmd_ = 0.0;
  double timeout_ = 0.0;
  bool saturated_ = false;
};

}  // namespace teleprog::control
