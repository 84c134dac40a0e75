#pragma once
// The monitored pairs (seed §5.6): one per pair of convex pieces of two bodies that the collision
// lists name and that can move relative to each other, and the distance state a step keeps per
// pair. Internal to tp_world (World::set_monitoring states the rules for users).

#include "operator_station/world/gjk.h"
#include "operator_station/world/model.h"

#include <vector>

namespace teleprog::world::detail {

/// The collision lists in force: the scene's, set_monitoring's, or the defaults.
struct Monitoring {
  std::vector<NamePair> wanted, unwanted;  ///< pairs of body names, order free
  /// false: the default lists (MO against every environment body wanted, every other moving
  /// body against every environment body unwanted); wanted/unwanted are then unused.
  bool explicit_lists = false;
};

/// One monitored pair of convex pieces.
struct MonitoredPair {
  int moving_body = -1, env_body = -1;    ///< env_body may move too (unwanted pairs only)
  int moving_shape = -1, env_shape = -1;  ///< engine handles of the two pieces
  bool wanted = true;
  GjkWarmStart warm;  ///< the pair's warm start, carried from step to step
};

/// A pair's distance at one configuration.
struct PairState {
  bool exact = false;    ///< d and the nearest points are valid at this configuration
  double d = 0, lb = 0;  ///< distance (when exact) and certified lower bound [m]
  bool overlapping = false;
  Vector3 pA = Vector3::Zero(), pB = Vector3::Zero();  ///< nearest points in W
};

/// Fills `out` with the monitored pairs of the bodies placed as `placement` (one per body):
/// for each listed body pair (unwanted first, so that a pair listed as both is unwanted, the
/// safe choice; a pair listed twice counts once) every piece pair, with the moving body first.
/// Inactive, hence left out: two environment bodies (nothing moves them), two bodies on one
/// frame (they never move relative to each other) and a wanted pair of two moving bodies
/// (contacts are between a moving body and the environment). held_body: the MO (-1: none).
/// @throws std::invalid_argument naming an unknown body and its list.
void build_pairs(const WorldModel& model, const std::vector<BodyPlacement>& placement,
                 const Monitoring& lists, int held_body, std::vector<MonitoredPair>& out);

}  // namespace teleprog::world::detail
