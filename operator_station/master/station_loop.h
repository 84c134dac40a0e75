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
};

class KinestheticLoop {
 public:
  /// @throws std::invalid_argument on invalid parameters (period, input, device).
  KinestheticLoop(world::World& world, const LoopParams& params);
  const LoopStep& step(const HandleSample& sample);

  filter::ModeController& modes() { return modes_; }
  MasterDevice& device() { return device_; }
  const world::StepResult& last_world() const { return *last_; }
  /// Handle pose in the master base frame.
  Pose X_BH() const { return device_.X_BM() * params_.X_MH; }

 private:
  world::World& world_;
  LoopParams params_;
  InputPipeline pipeline_;
  MasterDevice device_;
  filter::ModeController modes_;
  const world::StepResult* last_ = nullptr;
  filter::ConstraintSet constraints_;
  LoopStep out_;
};

}  // namespace teleprog::master
