#pragma once
// The remote workcell's physics (seed §4.8, §10.1): a Bullet world (double precision) with the
// PUMA 560 as a btMultiBody built from the robot model's DH geometry and the SAME effective
// dynamic parameters the controller uses (control::make_dynamic_model: link 1 gets a small mass,
// reflected motor inertia Jm G^2 on each joint axis, see dynamics.h), a compliant 6-axis wrist
// (a diagonal spring-damper between the flange and the gripper palm, computed each step and
// applied to both bodies) whose deflection gives the force/torque reading, a parallel-jaw gripper
// (two finger bodies on motorised prismatic joints in the palm, grasp detection: one movable object
// touching both fingers with at least grasp_force_N each, which is then welded to the palm), and
// the TRUE objects of a scenario (static ones fixed).
//
// Frames: W world, B robot base (model.X_WB), E flange (DH frame 6), S sensor / spring frame
// (X_ES on the flange side; the tool side coincides with it at zero deflection), P palm body.
// Wrench convention: the F/T reading F_S = (f, tau) is the wrench the TOOL EXERTS ON ITS
// SURROUNDINGS at the origin of S, in S axes, with the gripper's own weight calibrated out
// (zero in free space at rest; pressing down on a table reads f_z < 0 along world z).
// Units: SI. Bullet headers stay in the .cpp (pimpl).

#include "common/robot/geometry.h"
#include "common/robot/robot_model.h"
#include "common/scenario/scenario.h"
#include "remote_workcell/control/dynamics.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::sim {

using geometry::Pose;
using geometry::Vector3;
using geometry::Vector6;
using robot::Joints;

/// One true object for the physics: convex parts (vertex lists in the object frame O).
struct SimObject {
  std::string name;
  std::vector<std::vector<Vector3>> parts_O;  ///< each part is the convex hull of its points
  std::optional<Vector3> box_size_m;          ///< set for a single centred box (exact box shape)
  Pose X_WO = Pose::Identity();
  bool fixed = true;
  double mass_kg = 0.5;   ///< used when !fixed
  double friction = 0.5;  ///< Coulomb; a contact uses the smaller of its two bodies' values
};

/// The scenario object as a SimObject (mass_kg or, when absent, default_mass_kg).
SimObject sim_object(const scenario::Object& object, double default_mass_kg = 0.5);

struct SimOptions {
  double physics_hz = 1000.0;
  int solver_iterations = 10;
  control::DynamicOptions dynamics;   ///< payload is filled in by the sim (the gripper)
  bool joint_viscous_friction = true; ///< tau_f = -B G^2 qd on each joint (model's B, G)
  bool joint_limits = true;           ///< hard stops at the model's joint limits
  bool allow_sleeping = true;         ///< resting objects may sleep (never the robot or tool)
  scenario::WristParams wrist;
  scenario::SensorParams sensor;
  scenario::GripperParams gripper;
  robot::GripperParams gripper_geometry;  ///< palm and finger dimensions in the flange frame
  double initial_opening_m = robot::GripperParams{}.start_opening_m;
  double robot_friction = 1.0;            ///< robot links, palm and fingers
  double collision_margin_m = 0.001;
};

/// Options from a scenario's workcell section (rates, wrist, sensor, gripper).
SimOptions sim_options(const scenario::WorkcellParams& params);

struct ContactPair {
  std::string a, b;        ///< body names: "link1".."link6", "pedestal", "palm", "finger_left",
                           ///< "finger_right", or object names
  Vector3 p_W = Vector3::Zero();  ///< contact point (on b)
  Vector3 n_W = Vector3::Zero();  ///< contact normal on b, pointing towards a
  double normal_force_N = 0.0;    ///< from the last step's impulse
  double distance_m = 0.0;        ///< negative when penetrating
};

struct ObjectState {
  std::string name;
  Pose X_WO = Pose::Identity();
  Vector3 v_W = Vector3::Zero();  ///< velocity of the object origin
  Vector3 w_W = Vector3::Zero();
  bool fixed = true;
  bool sleeping = false;  ///< deactivated by the physics at rest: not integrated until woken
};

struct GripperState {
  double opening_m = 0.0;        ///< gap between the finger pads
  double command_m = 0.0;
  std::string grasped;           ///< "" when nothing is welded to the palm
  double squeeze_left_N = 0.0;   ///< normal force on each finger from the grasped / touched object
  double squeeze_right_N = 0.0;
};

class WorkcellSim {
 public:
  /// Builds the world with the arm at rest at q0 (and the wrist at its static deflection).
  /// @throws std::invalid_argument for a model without the PUMA structure, q0 outside the limits,
  /// bad options (non-positive rate, empty object parts, duplicate names).
  WorkcellSim(const robot::RobotModel& model, const std::vector<SimObject>& objects,
              const SimOptions& options, const Joints& q0);
  ~WorkcellSim();
  WorkcellSim(const WorkcellSim&) = delete;
  WorkcellSim& operator=(const WorkcellSim&) = delete;

  /// Joint torques [N m] applied from now on (until changed).
  void set_joint_torques(const Joints& tau);
  /// One physics step of 1 / physics_hz.
  void step();
  /// round(dt_s * physics_hz) physics steps (at least one).
  void step(double dt_s);
  /// Advances the clock by `steps` physics steps without simulating them: for a world at rest,
  /// where stepping would change nothing (the in-process rig's idle jump). steps >= 0.
  void skip_steps(long steps);
  double dt_s() const;
  double time_s() const;

  Joints q() const;
  Joints qd() const;
  /// Teleports the arm (and the tool, at its static deflection). For joint-space tests.
  void set_joint_state(const Joints& q, const Joints& qd = Joints::Zero());

  Pose X_WE() const;   ///< flange (DH frame 6) in W
  /// DH link frame L_link (1..6) in W from Bullet's own multibody state (for checking the build
  /// against the model's forward kinematics). @throws std::out_of_range for another index.
  Pose X_WL_bullet(int link) const;
  Pose X_WS() const;   ///< the sensor frame on the flange side (X_WE * X_ES)
  Pose X_WP() const;   ///< palm body (tool) in W; P has the flange's axes at zero deflection
  /// X_WT of the tool-side sensor frame: where S would be on the palm (differs from X_WS by the
  /// wrist deflection).
  Pose X_WS_tool() const;
  /// The F/T reading (see the header) with seeded Gaussian noise; noise-free version below.
  Vector6 wrench_S() const;
  Vector6 wrench_S_true() const;
  /// Wrist deflection of the tool side relative to the flange side, in S: (dp [m], rotvec [rad]).
  Vector6 wrist_deflection() const;

  /// Opening command [m] in [0, max_opening]; the fingers move at finger_speed with at most
  /// squeeze_force_N. Opening wider than the current opening releases a welded object.
  void set_gripper_opening(double opening_m);
  GripperState gripper() const;
  /// Welds a movable object to the palm at its current relative pose (a firm grasp).
  /// @return false when no such movable object exists.
  bool attach(const std::string& object);
  void detach();

  std::vector<ObjectState> objects() const;
  std::optional<ObjectState> object(const std::string& name) const;
  /// Teleports an object (zero velocity).
  void set_object_pose(const std::string& name, const Pose& X_WO);
  /// Every touching pair (distance <= 0.5 mm) after the last step.
  std::vector<ContactPair> contacts() const;

  /// The dynamic model the arm is built from, including the gripper as payload on link 6 (what
  /// the controller should use for gravity feed-forward).
  const control::DynamicModel& dynamic_model() const;
  const robot::RobotModel& model() const;
  const SimOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleprog::sim
