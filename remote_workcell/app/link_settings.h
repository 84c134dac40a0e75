#pragma once
// How the workcell sends over a given link (its profile, configs/links/*.yaml): the downlink queue
// that paces and orders what it sends (common/transport/downlink_queue.h) and how often an
// unanswered failure goes again. Shared by the remote_workcell process and the in-process rig so
// that both send alike.

#include "common/link_profile/link_profile.h"
#include "common/transport/downlink_queue.h"
#include "remote_workcell/app/workcell_runner.h"

#include <functional>

namespace teleprog::workcell {

/// The runner's link-dependent options: failure_repeat_s = the link's first retransmit timeout
/// (transport::initial_retransmit_timeout_s of its round trip) plus the serialisation of a
/// status down and of the station's answer up.
RunnerOptions runner_options_for(const link::LinkProfile& profile);

/// The downlink queue for the profile's downlink, charging each message `size` bytes (its frame
/// in the direction's format).
transport::DownlinkQueueConfig downlink_queue_config(const link::LinkProfile& profile,
                                                     std::function<std::size_t(const transport::Message&)> size);

}  // namespace teleprog::workcell
