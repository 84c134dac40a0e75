#pragma once
// The virtual world's state (Pinocchio's Data; its Model is WorldModel, model.h): everything a
// step reads and changes, with the scratch it needs preallocated, so that after the first steps
// a step allocates nothing unless the number of contacts grows. The frames' poses, where every
// body is (which frame it rides on, its pose there), the MO, the collision lists in force, the
// monitored pairs with their warm starts, the broad phase, and the last step's result.
//
// A configuration change (a body attached, detached or moved, other lists) marks the pairs out of
// date: the next step rebuilds them and starts the broad phase, warm starts and scratch afresh,
// exactly as a new World's first step does (world.h: why).

#include "operator_station/world/detail/broad_phase.h"
#include "operator_station/world/detail/pairs.h"
#include "operator_station/world/model.h"
#include "operator_station/world/motion.h"
#include "operator_station/world/query_recorder.h"

#include <string>
#include <vector>

namespace teleprog::world {

enum class StepStatus {
  ok,                          ///< the whole motion was applied (t = 1)
  stopped_at_contact,          ///< a wanted pair reached d = epsilon: fraction t < 1 applied
  refused_unwanted_collision,  ///< an unwanted pair would collide: no motion (t = 0)
  invalid_command,             ///< non-finite commanded pose: no motion
  /// Set by the station loop, never by the World: the arm behind E cannot follow the motion
  /// (joint limit, workspace, joint step; master::MotionGuard): no motion.
  refused_kinematics,
};
const char* to_string(StepStatus s);

struct StepResult {
  StepStatus status = StepStatus::ok;
  Pose X_WE = Pose::Identity();  ///< achieved end-effector pose (after realignment)
  double fraction = 1.0;         ///< contact coefficient t applied, in [0, 1]
  std::vector<Contact> contacts;      ///< wanted contacts after the step
  ConstraintSet constraints;          ///< Eq. 11, one per contact
  std::string blocking_1, blocking_2;  ///< the pair that limited t (moving body, environment)
  /// Smallest certified distance [m] over the monitored pairs within the step's reach (after
  /// evaluate or relocate: over the pairs evaluated exactly); infinity when there are none.
  double min_distance_m = 0;
  bool penetration = false;   ///< a monitored pair is below epsilon - tolerance (never expected)
  bool realigned = false;     ///< §5.5 realignment adjusted the pose
  int distance_queries = 0;   ///< narrow-phase distance calls in this step
};

namespace detail {

/// Per-step scratch, sized by the pairs' rebuild and the frame count (kept to avoid allocation).
struct StepScratch {
  // Per frame: the step's start and commanded poses, a trial configuration, the log of this
  // step's motion (computed for the frames near pairs ride on, and for all when the step stops
  // short; the others still hold an earlier step's) and its chord bound (for the motion bounds).
  std::vector<Pose> X0, X1, Xs;
  std::vector<Twist> twists;
  std::vector<ChordBound> motions;
  std::vector<char> frame_needed;  // per frame: a near pair rides on it (this step)
  // Per pair: the states at the bracket's ends and at the trial, the threshold (the envelope, or
  // the distance at the start when below it), this step's motion bound, near (within reach).
  std::vector<PairState> s_lo, s_try, s_hi;
  std::vector<double> thresholds, bounds;
  std::vector<char> near;
  std::vector<int> feature_start;  // per pair: M's and O's last supporting vertex (climb starts)
  std::vector<Contact> contacts;   // a pair's contacts while they are merged
};

}  // namespace detail

struct WorldData {
  /// The state of a new World: the model's bodies where it places them, E at X_WE, the other
  /// frames at the identity, the scene's collision lists (the defaults when it has none).
  WorldData(const WorldModel& model, const Pose& X_WE);

  // ---- configuration ----
  std::vector<Pose> X_WF;                 ///< per frame (0: E)
  std::vector<BodyPlacement> placement;   ///< per body
  int held_body = -1;                     ///< the MO (-1: none); rides on E
  std::string held_name;                  ///< its name ("" when none)
  bool realign = true;                    ///< §5.5 realignment on for the following steps
  detail::Monitoring monitoring;          ///< the collision lists in force

  // ---- monitored pairs and what the steps carry between them ----
  bool pairs_dirty = true;  ///< the configuration changed: rebuild the pairs before stepping
  std::vector<detail::MonitoredPair> pairs;
  std::vector<detail::PairState> state_now;  ///< per pair, at the current configuration
  bool state_now_valid = false;              ///< state_now holds for the frames' poses now
  detail::BroadPhase broad_phase;

  detail::StepScratch scratch;
  StepResult result;  ///< the last step's, evaluate's or relocate's
  int queries = 0;    ///< narrow-phase queries in the current call
  QueryRecorder* recorder = nullptr;  ///< not owned; null: no recording
};

namespace detail {
/// Rebuilds data.pairs from its lists and placements, and starts everything that depends on
/// them afresh: pair states, broad phase (every pair active, no travel), warm starts, climb
/// starts, scratch sizes. Afterwards data is as a new World's with that configuration.
/// @throws std::invalid_argument naming an unknown body in a list.
void rebuild_pairs(const WorldModel& model, WorldData& data);
}  // namespace detail

}  // namespace teleprog::world
