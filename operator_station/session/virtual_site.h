#pragma once
// The operator's virtual copy of the remote site (seed §3.1, §5): the World of the operator's model
// with the gripper on E, the kinematic PUMA 560 that must follow every motion the World achieves
// (ArmGuard, arm_guard.h), the kinesthetic loop on both (§4.3-4.4, §6), and what the hand holds or
// pushes.
//
// The tool. The World has no gripper geometry of its own: the parallel-jaw gripper's fingers are
// modelled as one box (the fingers' bounding box in E at the gripper's opening) named kToolName,
// riding on E from the start. While the hand holds nothing the tool is the World's moving object
// MO, so its contacts with the scene are the wanted ones. A grasped object becomes MO with the tool
// riding on E beside it (its contacts with the environment unwanted); an object being pushed
// (§6.4: rigidly attached to E while pushing) likewise, and when a grasped object pushes, both ride
// on E with wanted contacts and only the fingers must keep clear.
//
// Sensed poses (environment updates, §4.9) are staged and applied at the next change of the model
// (apply_staged, or any grasp, release, push or rollback), never under an ongoing contact of MO:
// the caller applies them when the last cycle touched nothing.
//
// The World is built once (the model and the tool); grasp, release, push and sensed poses change
// its configuration in place (World::attach, detach, grasp, release, move_object). Every change
// moves MO out of any penetration sensed poses leave (World::separate), puts the arm at E again
// and starts a new kinesthetic loop on the World (the loop's filters and mode controller start
// afresh, as they do for a new contact configuration). A plain object over injected time: no
// clock, thread or I/O.
//
// Frames: W world, E the commanded end effector (DH frame 6 of the PUMA, the flange's frame;
// X_6E = I), O an object. Units SI.

#include "common/robot/geometry.h"
#include "common/robot/kinematics.h"
#include "common/robot/robot_model.h"
#include "operator_station/master/operator_io.h"
#include "operator_station/master/station_loop.h"
#include "operator_station/session/task_dialogue.h"
#include "operator_station/world/world.h"

#include <map>
#include <memory>
#include <string>

namespace teleprog::session {

class ArmGuard;

/// The name of the tool box the session adds to the operator's model.
inline constexpr const char* kToolName = "tool";

/// The tool for a gripper opening [m], at E = X_WE: its shape is the fingers' bounding box (the
/// contact features), its pieces the two fingers (the distances), so an object fits between them.
world::Object tool_object(double opening_m, const geometry::Pose& X_WE);

/// What the hand holds: the grasped object ("" none) and its pose in E.
struct Grip {
  std::string object;
  geometry::Pose X_EO = geometry::Pose::Identity();
};

struct SiteParams {
  world::WorldParams world;
  master::LoopParams loop;
  double gripper_opening_m = robot::GripperParams{}.start_opening_m;  ///< the fingers' opening: the tool's size
};

class VirtualSite {
 public:
  /// The model `scene` (without the tool; it must not name an object kToolName), the arm at q0
  /// (its flange at X_WE0) and the tool at X_WE0.
  /// @throws std::invalid_argument when the scene names an object kToolName, or the arm cannot
  /// start at q0 (joint limits, collisions; ArmGuard) naming what is wrong.
  VirtualSite(world::Scene scene, const robot::RobotModel& robot, const robot::Joints& q0,
              const SiteParams& params, const geometry::Pose& X_WE0);
  ~VirtualSite();
  VirtualSite(const VirtualSite&) = delete;
  VirtualSite& operator=(const VirtualSite&) = delete;

  /// What one loop cycle did.
  struct CycleResult {
    master::LoopStep step;               ///< the loop step
    std::string blocking_1, blocking_2;  ///< the pair that limited or refused the cycle's motion
    std::string push_started;            ///< pushing began on this object ("" none)
    std::string push_ended;              ///< pushing this object ended ("" none)
  };
  /// One Cartesian cycle of the kinesthetic loop with the handle reading; begins or ends pushing
  /// as the mode controller decides (last_world() is then the changed model's contacts).
  CycleResult cycle(const master::HandleSample& handle);
  /// The operator's mode selection, applied at the next cycle.
  void select_mode(filter::Mode mode);
  /// Grasps `object` where it is (it becomes MO). @throws std::logic_error when it is not in the
  /// World (callers check names first).
  void grasp(const std::string& object);
  /// Releases what is held where it is; false when nothing is.
  bool release();
  /// Stages a sensed pose of an object (applied at the next change of the model), or unstages it.
  void stage(const std::string& object, const geometry::Pose& X_WO);
  void unstage(const std::string& object);
  bool has_staged() const { return !staged_.empty(); }
  /// Applies the staged poses now (objects held or pushed move with E and keep theirs).
  void apply_staged();
  /// Puts E at X_WE holding `grip`, pushing nothing, the staged poses applied (a rollback).
  void roll_back(const geometry::Pose& X_WE, const Grip& grip);
  /// The on-line task dialogue (task_dialogue.h): changes the model's task information and
  /// puts the World in its configuration again (the loop starts afresh, as after any change of
  /// the model). @throws std::invalid_argument from apply_task_edit; nothing changes then.
  void edit_task(const TaskEdit& edit);
  /// The sensed poses staged and not yet applied.
  const std::map<std::string, geometry::Pose>& staged() const { return staged_; }
  /// Evaluates the World where it is: whether MO has a wanted contact now.
  bool in_contact();

  const world::World& world() const { return *world_; }
  /// The model's objects at their current poses, the tool excluded (held and pushed objects at
  /// their pose when they were grasped or pushing began).
  const world::Scene& model() const { return scene_; }
  const world::StepResult& last_world() const;
  filter::Mode mode() const;
  const filter::PushState& push() const;
  const Grip& grip() const { return grip_; }
  const std::string& pushed() const { return pushed_; }
  /// The arm following E, nullptr while it cannot reach E (its checks are off until the next
  /// change of the model).
  const ArmGuard* arm() const { return arm_.get(); }
  robot::Joints q_arm() const;
  /// Fills what the operator sees now.
  void observe(master::Observation& out) const;

 private:
  /// Takes the staged poses of the objects not on E into the model (configure() applies them).
  void place_staged();
  /// Puts the World in the configuration of grip_ and pushed_ (see the .cpp), then settle().
  void configure();
  void set_model_pose(const std::string& object, const geometry::Pose& X_WO);
  /// The scene's collision lists, or the World's defaults when it gives none.
  void restore_monitoring();
  /// Lists for a grasped object pushing another: both wanted against the rest, the tool unwanted.
  void monitor_held_pusher();
  /// After a change of the configuration: out of penetration, the arm at E, a loop on the World.
  void settle(bool at_start);
  void rebuild_arm(bool at_start);
  void make_loop();
  void begin_push();
  void end_push();

  SiteParams params_;
  world::Scene scene_;
  robot::RobotModel robot_;
  robot::Joints q_arm_;  // the arm's last configuration while it followed E
  Grip grip_;
  std::string pushed_;  // the object attached to E while pushing, "" otherwise
  geometry::Pose X_EO_pushed_ = geometry::Pose::Identity();
  filter::PushState push_state_;  // the push carried across changes of the model
  geometry::Pose X_ET_tool_ = geometry::Pose::Identity();  // the tool on E
  std::map<std::string, geometry::Pose> staged_;  // sensed X_WO not yet applied
  std::unique_ptr<world::World> world_;
  std::unique_ptr<ArmGuard> arm_;
  std::unique_ptr<master::KinestheticLoop> loop_;
};

}  // namespace teleprog::session
