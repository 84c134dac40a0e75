#pragma once
// The Cartesian loop of the operator station (§4.3-4.4, §6, §10.1): handle reading -> Δd ->
// master workspace check -> slave Δd_E -> mode controller + filter -> virtual world step ->
// backdrive the master with the achieved motion -> rendered force -> reindexing.
// The loop rate is a parameter (the seed ran 30 Hz); step() is a plain function of the state
// (no clock, no thread), driven by an executor.

#include "operator_station/filter/mode_controller.h"
#include "operator_station/master/device.h"
#include "operator_station/master/haptics.h"
#include "operator_station/master/source.h"
#include "operator_station/world/world.h"

#include <string>
#include <vector>

namespace teleprog::master {

struct LoopParams {
  double period_s = 1.0 / 30.0;  ///< Cartesian cycle (seed §10.1: 30 Hz)
  InputParams input;
  Pose X_MH = Pose::Identity();  ///< handle frame on the master end effector
  WorkspaceScaling scaling;
  DeviceParams device;
  filter::FilterParams filter;
  CouplingParams coupling;
  std::uint32_t clutch_button_mask = 0;  ///< buttons that hold the manual clutch (0: none)
};

/// What a guard says of the virtual world's achieved motion.
struct GuardVerdict {
  bool accepted = true;
  bool collision = false;            ///< refused by an unwanted collision (else by the kinematics)
  std::string object_1, object_2;    ///< the colliding pair (robot body first) when collision
  std::string message;               ///< names the joint, limit or both objects; "" when accepted
};

/// A check the virtual world's achieved motion must also pass before the master follows it: the
/// arm behind the tool (joint limits, workspace, links against the scene; seed §5.1, §5.6). A
/// port: the station's application plugs the kinematic slave in; the loop has none by default.
class MotionGuard {
 public:
  virtual ~MotionGuard() = default;
  /// The world moved E to X_WE (world frame) in this cycle: follow it, or refuse and stay where
  /// the guard was. Called from the real-time loop: must not throw.
  virtual GuardVerdict follow(const Pose& X_WE) = 0;
};

struct LoopStep {
  Displacement commanded_E;  ///< operator's Δd for the slave, in E
  Displacement achieved_E;   ///< motion the virtual slave made, in E
  filter::Mode mode = filter::Mode::free_general;
  filter::FilterStatus filter_status = filter::FilterStatus::ok;
  world::StepStatus world_status = world::StepStatus::ok;
  DeviceState device_state = DeviceState::tracking;
  DeviceUpdate device;
  Wrench rendered_B;           ///< virtual-coupling wrench on the handle, master base frame
  bool push_attach_failed = false;  ///< pushing needs the gripper itself as MO (world.h)
  GuardVerdict guard;               ///< the guard's verdict on this cycle's motion (accepted if none)
};

class KinestheticLoop {
 public:
  /// @throws std::invalid_argument on invalid parameters (period, input, device).
  KinestheticLoop(world::World& world, const LoopParams& params);
  const LoopStep& step(const HandleSample& sample);

  filter::ModeController& modes() { return modes_; }
  MasterDevice& device() { return device_; }
  /// The world step of the last cycle; when the guard refused its motion, the world back where
  /// it was with status refused_unwanted_collision or refused_kinematics and the pair named.
  const world::StepResult& last_world() const { return *last_; }
  /// Every achieved motion must also pass `guard` (not owned; nullptr: none). It must be at the
  /// world's current E.
  void set_guard(MotionGuard* guard) { guard_ = guard; }
  /// Handle pose in the master base frame.
  Pose X_BH() const { return device_.X_BM() * params_.X_MH; }

 private:
  world::World& world_;
  LoopParams params_;
  InputPipeline pipeline_;
  MasterDevice device_;
  filter::ModeController modes_;
  const world::StepResult* last_ = nullptr;
  /// Undoes the world step when the guard refuses its motion; returns the result to publish.
  const world::StepResult& guarded(const Pose& X_WE_before);
  MotionGuard* guard_ = nullptr;
  world::StepResult refused_;         // the world's state after an undone step, marked refused
  std::vector<Pose> X_WF_before_;     // frames 1..n before the step (scratch)
  filter::ConstraintSet constraints_;
  LoopStep out_;
};

}  // namespace teleprog::master
