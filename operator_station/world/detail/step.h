#pragma once
// World::step as a plain function over the model and the data (seed §5.4-§5.7). Internal to
// tp_world; world.h documents the behaviour.

#include "operator_station/world/data.h"
#include "operator_station/world/model.h"

#include <vector>

namespace teleprog::world::detail {

/// Moves E towards X_WE_cmd and frames 1..n towards X_WF_cmd[0..n-1] (those not given stay) as
/// far as allowed; see World::step. Never throws for a bad command (invalid_command).
const StepResult& step(const WorldModel& m, WorldData& d, const Pose& X_WE_cmd,
                       const std::vector<Pose>& X_WF_cmd);

}  // namespace teleprog::world::detail
