#pragma once
// Pair evaluation shared by the step and the evaluations at the current pose: the narrow phase
// over the active pairs, the contacts of the wanted pairs at contact (§5.5), the result's
// constraints (Eq. 11) and figures; and World::evaluate / World::relocate themselves. Internal
// to tp_world: plain functions over the model and the data.

#include "operator_station/world/data.h"
#include "operator_station/world/model.h"

#include <vector>

namespace teleprog::world::detail {

/// A body's pose in W with the frames at X_WF (its placement's frame, or fixed in W).
inline Pose piece_pose(const WorldData& d, int body, const std::vector<Pose>& X_WF) {
  const BodyPlacement& b = d.placement[static_cast<std::size_t>(body)];
  return b.frame != kEnvironment ? Pose(X_WF[static_cast<std::size_t>(b.frame)] * b.X_FB) : b.X_FB;
}

/// A pair's contact envelope: epsilon_m for a wanted pair, unwanted_epsilon_m (a safety margin)
/// for an unwanted one.
inline double envelope_m(const WorldParams& p, const MonitoredPair& u) {
  return u.wanted ? p.epsilon_m : p.unwanted_epsilon_m;
}

/// How close a pair's pieces may be at the step's start and still meet within the step: the
/// envelope, its motion bound and the contact tolerance (+1 nm). A certified lower bound above
/// it rules the pair out for the step.
inline double reach_m(const WorldParams& p, const MonitoredPair& u, double bound_m) {
  return envelope_m(p, u) + bound_m + (p.contact_tolerance_m + 1e-9);
}

/// Evaluates the active pairs at the configuration X_WF into out: all of them (`all`, with a
/// bounding-sphere cull against the reach) or only the near ones. far_as_bound: a pair whose
/// certified lower bound rules out contact within this step (the cull's test) may come back as
/// that bound (not exact), unrefined: the step sets such pairs aside.
void evaluate_pairs(const WorldModel& m, WorldData& d, const std::vector<Pose>& X_WF,
                    std::vector<PairState>& out, bool all, bool far_as_bound = false);

/// d.result.contacts: the contacts of the active wanted pairs at contact in `state`, features
/// found on the B-reps (§5.5), merged per body pair at concave features.
void collect_contacts(const WorldModel& m, WorldData& d, const std::vector<Pose>& X_WF,
                      const std::vector<PairState>& state);

/// A step, evaluate or relocate begins: no queries yet (the recorder drops the last call's).
inline void begin_call(WorldData& d) {
  d.queries = 0;
  if (d.recorder != nullptr) d.recorder->begin();
}

/// Status ok, no blocking pair, not realigned, no penetration.
void reset_result(StepResult& r);
/// Completes d.result at fraction t: E's pose, the constraints, the smallest distance,
/// penetration, the query count.
const StepResult& finish(const WorldModel& m, WorldData& d, double fraction);

/// World::evaluate.
const StepResult& evaluate(const WorldModel& m, WorldData& d);
/// World::relocate (poses already checked).
const StepResult& relocate(const WorldModel& m, WorldData& d, const Pose& X_WE, const std::vector<Pose>& X_WF);
/// World::separate.
double separate(const WorldModel& m, WorldData& d, double max_m);

}  // namespace teleprog::world::detail
