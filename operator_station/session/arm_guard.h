#pragma once
// The arm behind the live session's tool (seed §5.1, §5.6). The live session's World moves the
// tool (or what it holds or pushes) as MO and finds its wanted contacts; this guard follows every
// motion that World achieved with the kinematic PUMA 560 of the virtual slave, so that a motion
// the arm cannot make is refused and freezes the master like any unwanted collision:
//  - beyond a joint limit or the workspace, or a joint jump above the slave's max_joint_step_rad
//    (message names the joint or the limit);
//  - an arm link against a scene object, a held object against the arm, the arm against itself
//    (message names both bodies: "unwanted collision: link 3 (puma.link3) would hit 'table'").
//
// The guard's World holds the scene, the arm and the gripper; every one of its pairs is
// unwanted: links 0-6 against every monitored scene object (the held object included, which rides
// on E), the palm against every monitored scene object but the held one, and the slave's
// self-collision pairs. The fingers are not monitored here: the session's tool box, which encloses
// them, carries their contacts in the session's World. Objects named in `ignored` (an object being
// pushed, whose pose the guard's scene does not follow) are not monitored.
//
// E is the flange (DH frame 6), as in the live session. A plain step object: no clock or I/O.

#include "operator_station/master/station_loop.h"
#include "operator_station/slave/virtual_slave.h"

#include <optional>
#include <string>
#include <vector>

namespace teleprog::session {

struct ArmGuardOptions {
  world::WorldParams world;
  double opening_m = robot::GripperParams{}.start_opening_m;  ///< gripper opening (the session's)
  std::string held;                   ///< object attached to E ("" none); placed in `scene` already
  std::vector<std::string> ignored;   ///< scene objects the guard does not monitor
};

class ArmGuard final : public master::MotionGuard {
 public:
  /// The arm at configuration q in `scene` (the session's model without its tool).
  /// @throws std::invalid_argument when q is outside the joint limits or in self-collision
  /// (naming the joint or both links), a monitored pair starts inside the unwanted-collision
  /// envelope (naming it), a name in options is unknown, or the held object is fixed.
  ArmGuard(const world::Scene& scene, const robot::RobotModel& model, const robot::Joints& q,
           const ArmGuardOptions& options);

  master::GuardVerdict follow(const geometry::Pose& X_WE) override;

  const robot::Joints& q() const { return slave_.q(); }
  const slave::VirtualSlave& slave() const { return slave_; }

 private:
  slave::VirtualSlave slave_;
};

}  // namespace teleprog::session
