#pragma once
// The workcell's side of a slow downlink: what it sends waits here, in priority order, and is
// handed to the link only as fast as the link carries it (the link's own queue stays short), so
// that what the station needs first gets there first:
//   0. command statuses and alerts (the protocol's acknowledgements and the remote's results and
//      errors: never dropped);
//   1. environment updates (sensed poses the station corrects its model with);
//   2. workcell states (sparse telemetry: only the newest is kept, and states take at most
//      `state_share` of the link's time, so their rate follows the downlink's bandwidth).
// Waiting messages are merged where a newer one says everything an older one did: a newer
// status of the same command replaces the older one in its place, a newer answer to the same
// environment request replaces the older one; a status leaves with the newest cumulative
// acknowledgement the workcell gave. On a fast link nothing ever waits: every message leaves as
// soon as it is pushed, in push order.
//
//   transport::DownlinkQueueConfig config;
//   config.link = {1200, 16};                       // the profile's downlink
//   config.size = &transport::compact_frame_size;   // what the gateway charges
//   transport::DownlinkQueue q(config);
//   for (auto& m : runner.step(dt)) q.push(std::move(m), now);
//   for (auto& m : q.take(now)) endpoint.publish(m);
//
// A plain step object on injected time.

#include "common/transport/messages.h"
#include "common/transport/reliable.h"

#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

namespace teleprog::transport {

struct DownlinkQueueConfig {
  LinkRate link;  ///< the downlink's rate and framing (bandwidth 0: unlimited, nothing waits)
  /// Bytes the link charges for a message (its frame's size); default estimate_wire_size.
  std::function<std::size_t(const Message&)> size;
  /// Transmitter time a message may find queued ahead of it at the link [s].
  double max_backlog_s = 0.5;
  /// The largest share of the link's time states may take, in (0, 1].
  double state_share = 0.2;
  /// Statuses leave with only what the station reads of them (slim_status): for slow links,
  /// whose compact frames spend no bytes on default fields.
  bool slim_statuses = false;
};

/// A status without what the station acts on only for a failure: a done status keeps its
/// termination, an accepted, started or discarded one only its command and acknowledgement (the
/// remote's pose reaches the station in the sparse WorkcellState); failed and rejected statuses
/// keep everything (the station's recovery starts from them).
CommandStatus slim_status(CommandStatus status);

struct DownlinkQueueStats {
  std::uint64_t pushed = 0;
  std::uint64_t released = 0;
  std::uint64_t states_superseded = 0;    ///< a newer state replaced a waiting one
  std::uint64_t statuses_merged = 0;      ///< a newer status of the same command replaced one
  std::uint64_t updates_merged = 0;       ///< a newer answer to the same request replaced one
};

class DownlinkQueue {
 public:
  /// @throws std::invalid_argument for a negative backlog or a state share outside (0, 1].
  explicit DownlinkQueue(DownlinkQueueConfig config);

  /// A message the workcell sends at now_s (LinkStatistics are local: ignored).
  void push(Message message, double now_s);
  /// What to hand the link at now_s, in order.
  std::vector<Message> take(double now_s);
  /// The earliest time take() may return something (nullopt: nothing waits).
  std::optional<double> next_release_s() const;
  std::size_t waiting() const;
  const DownlinkQueueStats& stats() const { return stats_; }

 private:
  int lane_of(const Message& m) const;
  bool merge(Message& message);
  bool may_release(int lane, double now_s) const;
  void release(Message message, int lane, double now_s);
  double backlog_free_s() const;

  DownlinkQueueConfig config_;
  std::deque<Message> lanes_[3];
  std::vector<Message> out_;       // released, for the next take()
  std::uint64_t ack_seq_ = 0;      // the newest cumulative acknowledgement pushed
  double tx_free_s_ = -1e300;      // when the link's transmitter finishes what it was handed
  double next_state_s_ = -1e300;   // the state budget: no state before this
  DownlinkQueueStats stats_;
};

}  // namespace teleprog::transport
