#pragma once
// The commands of one stream's motion (internal to tp_cmdgen): the set-up its kind needs
// (Tolerance, Contact, task frame, AssignMode, Force), then per segment kept by the §7 filter
// the last motion's guard, Time and the motion command (docs/command_generation.md §2-§4).

#include "operator_station/cmdgen/detail/remote_state.h"
#include "operator_station/cmdgen/detail/stream_plan.h"

#include <optional>
#include <vector>

namespace teleprog::cmdgen::detail {

/// What the commands of a stream are composed with besides its plan.
struct ComposeContext {
  const GeneratorConfig& config;
  const Quanta& quanta;
  const Matrix3& R_BW;                        ///< the world's axes in B
  const std::optional<ContactKey>& last_primary;  ///< the previous stream's primary contact
};

/// Appends the commands of the motion over `samples` (the stream's samples, `kept` the indices
/// the filter kept) to `out` and advances `remote`. A stream whose motions all round to zero
/// emits nothing and leaves `remote` as it was. Returns whether any motion was emitted.
bool compose_motion(const StreamPlan& plan, const std::vector<Sample>& samples,
                    const std::vector<std::size_t>& kept, const ComposeContext& context,
                    RemoteState& remote, std::vector<lang::Command>& out);

}  // namespace teleprog::cmdgen::detail
