#include "remote_workcell/app/link_settings.h"

#include "common/transport/link_frame.h"
#include "common/transport/reliable.h"

namespace teleprog::workcell {
namespace {

constexpr std::size_t kStatusBytes = 160;   // a failed status with its reason (compact or not)
constexpr std::size_t kControlBytes = 40;   // the station's answer (a control message)

transport::LinkRate rate_of(const link::DirectionSpec& d) { return {d.bandwidth_bps, d.framing_overhead_bytes}; }

}  // namespace

RunnerOptions runner_options_for(const link::LinkProfile& profile) {
  RunnerOptions o;
  o.failure_repeat_s = transport::initial_retransmit_timeout_s(profile.uplink.delay_s + profile.downlink.delay_s) +
                       rate_of(profile.downlink).serialisation_s(kStatusBytes) +
                       rate_of(profile.uplink).serialisation_s(kControlBytes);
  return o;
}

transport::DownlinkQueueConfig downlink_queue_config(const link::LinkProfile& profile,
                                                     std::function<std::size_t(const transport::Message&)> size) {
  transport::DownlinkQueueConfig c;
  c.link = rate_of(profile.downlink);
  c.size = std::move(size);
  c.slim_statuses = transport::frame_format_for(profile.downlink.bandwidth_bps) == transport::FrameFormat::kCompact;
  return c;
}

}  // namespace teleprog::workcell
