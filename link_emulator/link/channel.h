#pragma once
// One direction of the emulated link as a pure, deterministic discrete-event model, and the pair
// of directions built from a profile. No clock, thread or I/O: callers pass mission time in.
// Semantics (serialisation, queue, loss, duplication, outages, seeding): docs/link_model.md.

#include "common/transport/messages.h"
#include "common/link_profile/link_profile.h"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <queue>
#include <random>
#include <vector>

namespace teleprog::link {

/// One direction. Messages are identified by a caller-chosen id (the channel never looks inside
/// them; only their payload size matters). Every submitted id produces exactly one non-duplicate
/// event (delivered, or dropped with a reason), plus at most one delivered duplicate.
///
/// Not thread-safe. Deterministic: the same spec, seed and call sequence give the same events,
/// whatever the poll cadence.
class LinkChannel {
 public:
  /// @throws std::invalid_argument when the spec is invalid (see validate()).
  LinkChannel(DirectionSpec spec, std::uint64_t seed);

  /// Offers a message of `payload_bytes` (e.g. its CDR-serialised size) at mission time now_s.
  /// A message refused by a full queue (or one it displaces) shows up as a kQueueFull event in
  /// the next poll(). @throws std::invalid_argument if now_s is earlier than a time already
  /// passed to submit() or poll(), or not finite.
  void submit(std::uint64_t id, std::size_t payload_bytes, double now_s);

  struct Event {
    std::uint64_t id = 0;
    double time_s = 0;            ///< arrival when delivered; the instant of the drop otherwise
    bool delivered = false;
    DropReason reason = DropReason::kNone;  ///< kNone when delivered
    bool duplicate = false;       ///< the second copy of a delivered message
    double submit_s = 0;          ///< when the message was submitted
    bool last_for_id = true;      ///< no further event will follow for this id
  };
  /// Every delivery and drop with time_s <= now_s not yet returned, in time order (ties in the
  /// order they were decided). Times are non-decreasing across calls too.
  /// @throws std::invalid_argument if now_s goes backwards (as submit()).
  std::vector<Event> poll(double now_s);

  /// The earliest time at which poll() may return something new (a pending event, or the end of
  /// the current transmission when messages wait behind it); nullopt when the channel is idle.
  /// It may lie before now_s() when an event is already due: poll at max(next, now). Polling
  /// there always makes progress.
  std::optional<double> next_event_time() const;
  /// The latest time passed to submit() or poll() (-infinity before the first call).
  double now_s() const { return last_time_s_; }

  /// Outcome counters count events already returned by poll(); offered/bytes_offered count at
  /// submit. Bytes are payload bytes (framing excluded). latency_sum_s sums arrival - submit over
  /// delivered originals (duplicates excluded).
  struct Counters {
    std::uint64_t offered = 0, delivered = 0, dropped_loss = 0, dropped_queue = 0,
                  dropped_outage = 0, duplicated = 0, bytes_offered = 0, bytes_delivered = 0;
    double latency_sum_s = 0;
  };
  const Counters& counters() const { return counters_; }
  const DirectionSpec& spec() const { return spec_; }

  /// Messages waiting for or in transmission (as of the last submit/poll time).
  std::size_t queued_messages() const { return waiting_.size() + (current_ ? 1 : 0); }
  /// Wire bytes (payload + framing) waiting for or in transmission.
  std::size_t queued_bytes() const { return queued_bytes_; }
  /// Serialisation time of a payload on this channel: 8 (payload + framing) / bandwidth_bps
  /// (0 when the bandwidth is unlimited).
  double serialisation_time_s(std::size_t payload_bytes) const;

 private:
  struct Queued {
    std::uint64_t id;
    std::size_t payload_bytes;
    std::size_t wire_bytes;
    double submit_s;
  };
  struct InTransmission {
    Queued message;
    double tx_end_s;
  };
  struct Pending {
    Event event;
    std::uint64_t order;
    std::size_t payload_bytes;
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      return a.event.time_s != b.event.time_s ? a.event.time_s > b.event.time_s
                                              : a.order > b.order;
    }
  };

  void check_time(double now_s);
  void advance(double now_s);
  void start_transmission(const Queued& message);
  void push(const Event& event, std::size_t payload_bytes);
  void drop_queued(const Queued& message, double now_s);
  double uniform01();
  double draw_jitter_s();
  bool draw_loss();

  DirectionSpec spec_;
  std::mt19937_64 rng_;
  std::deque<Queued> waiting_;
  std::optional<InTransmission> current_;
  std::size_t queued_bytes_ = 0;
  double tx_free_s_;            // when the transmitter finished (or skipped) its last message
  double last_arrival_s_;       // latest scheduled delivery (order keeping)
  double last_time_s_;          // latest time passed in (monotonicity check)
  bool burst_bad_ = false;      // Gilbert–Elliott state; starts good
  std::uint64_t next_order_ = 0;
  std::priority_queue<Pending, std::vector<Pending>, Later> pending_;
  Counters counters_;
};

/// The seed of one direction's generator derived from a run seed: splitmix64 of
/// run_seed + (k + 1) * 0x9E3779B97F4A7C15 with k = 0 for the uplink and 1 for the downlink, so
/// the two directions draw independent streams and a run is reproduced by its one seed.
std::uint64_t channel_seed(std::uint64_t run_seed, transport::Direction direction);

/// Both directions of a profile. uplink = station -> workcell (CommandStream, OperatorControl);
/// downlink = workcell -> station.
class Link {
 public:
  /// @throws std::invalid_argument when either direction's spec is invalid.
  Link(const LinkProfile& profile, std::uint64_t run_seed);

  LinkChannel& uplink() { return uplink_; }
  LinkChannel& downlink() { return downlink_; }
  const LinkChannel& uplink() const { return uplink_; }
  const LinkChannel& downlink() const { return downlink_; }
  /// The channel of kUplink or kDownlink. @throws std::invalid_argument for kLocal.
  LinkChannel& channel(transport::Direction direction);
  const LinkProfile& profile() const { return profile_; }
  std::uint64_t run_seed() const { return run_seed_; }
  /// The earlier of the two channels' next_event_time().
  std::optional<double> next_event_time() const;

 private:
  LinkProfile profile_;
  std::uint64_t run_seed_;
  LinkChannel uplink_;
  LinkChannel downlink_;
};

}  // namespace teleprog::link
