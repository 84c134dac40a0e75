#pragma once
// The station loop's parameters from a scenario's `station:` section (docs/station_params.md):
// the input pipeline (§4.3), master -> slave scaling, the master device and reindexing (§10.2)
// and the motion-filter constants (§6). Absent keys keep the given defaults.

#include "common/config/config.h"
#include "operator_station/master/station_loop.h"

namespace teleprog::master {

/// `base` with the values of `station` applied (keys: filter, input, scaling, device,
/// coupling). @throws config::Error naming the file, line and key for an unknown key, a value
/// of the wrong type, or one out of range (the message says the range); the resulting input and
/// device parameters are also validated.
LoopParams load_loop_params(const config::Node& station, LoopParams base = {});

}  // namespace teleprog::master
