#pragma once
// Model consistency (seed §4.9): which object poses the workcell senses go into the operator's
// model. An EnvironmentUpdate reports the remote's objects after the commands up to its
// related_seq; an object the operator has grasped, released or pushed since (in the virtual world,
// a round trip ahead of the remote) was sensed where it no longer is in the model, so such an
// update is stale for it. The workcell's error report of the error being recovered, and the
// answer to the station's own request while a recovery waits for it, are the current state and
// apply to every object. Poses that differ from the model are staged
// in the VirtualSite (applied at the next change of the model), poses that agree unstage.
//
// Frames: W world, O object.

#include "common/transport/messages.h"
#include "operator_station/session/virtual_site.h"

#include <cstdint>
#include <map>
#include <string>

namespace teleprog::session {

/// A pose on the wire as a Pose (the quaternion normalised).
geometry::Pose to_pose(const transport::PoseValue& value);

class ModelUpdates {
 public:
  /// The operator moved `object` (grasp, release, pushing begun or ended) before the command
  /// `from_seq`: poses sensed before that command runs are stale for it.
  void moved(const std::string& object, std::uint64_t from_seq);
  /// Stages in `site` the sensed poses of `update` that differ from site.model() and are not
  /// stale (every one when `current`), unstages those that agree; objects the model lacks are
  /// ignored (the model gains no objects here). With `current` the update's poses are kept as
  /// sensed_current().
  void receive(const transport::EnvironmentUpdate& update, bool current, VirtualSite& site);
  /// Every object pose of the last current update (X_WO by name).
  const std::map<std::string, geometry::Pose>& sensed_current() const { return sensed_; }

 private:
  std::map<std::string, std::uint64_t> moved_from_seq_;
  std::map<std::string, geometry::Pose> sensed_;
};

}  // namespace teleprog::session
