#pragma once
// The in-memory transport: two transport::Endpoint objects joined by the link model, on an
// injected clock (a SimulatedClock in tests and experiments). Same model and seed as the DDS
// link emulator, so an in-process run and a distributed run see the same link behaviour; like
// it, each message crosses as its link frame (common/transport/link_frame.h: a command stream
// packed by the compact codec), decoded on the far side.

#include "common/time/clock.h"
#include "common/transport/link_frame.h"
#include "common/transport/messages.h"
#include "common/transport/transport.h"
#include "link_emulator/link/channel.h"
#include "link_emulator/link/gateway.h"
#include "common/link_profile/link_profile.h"
#include "link_emulator/link/stats.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

namespace teleprog::link {

/// The station and the workcell connected through a Link. The station publishes uplink topics
/// (transport::direction_of(topic) == kUplink) and takes downlink ones; the workcell the reverse.
/// Publishing a topic of the other direction (or a local one such as LinkStatistics), or a
/// command stream that does not fit a link frame (transport::pack_for_link), returns false and
/// sends nothing.
///
/// Every publish() and take() first polls both channels at clock.now_s(); take() returns the
/// messages whose arrival <= now in arrival order. Single-threaded; the clock and the link must
/// outlive the endpoints handed out. Not copyable or movable (the endpoints point back here).
class InMemoryLink {
 public:
  /// Bytes a message occupies on the link before the profile's framing overhead: the CDR size of
  /// its link frame (dds::link_frame_size; transport::estimate_wire_size bounds it).
  using SizeFunction = std::function<std::size_t(const transport::Message&)>;

  /// @throws std::invalid_argument when the profile's specs are invalid or `size` is empty.
  InMemoryLink(const LinkProfile& profile, std::uint64_t run_seed, const time::Clock& clock,
               SizeFunction size = &transport::estimate_wire_size);
  InMemoryLink(const InMemoryLink&) = delete;
  InMemoryLink& operator=(const InMemoryLink&) = delete;

  transport::Endpoint& station() { return station_; }
  transport::Endpoint& workcell() { return workcell_; }

  /// The earliest mission time at which a take() may return something new (see
  /// LinkChannel::next_event_time); nullopt when nothing is in flight. An executor that jumps
  /// to this time and calls take() on both endpoints always makes progress.
  std::optional<double> next_delivery_time() const { return link_.next_event_time(); }

  /// Polls both channels at clock.now_s() (publish and take do this themselves).
  void update();

  /// Keeps a MessageRecord per message (on: the default) or none (off: records() and
  /// take_completed_records() stay empty, statistics() is unchanged: it counts on the channels).
  /// Off for long in-process runs, which never read the records: a soak of 10 000 commands
  /// publishes ~10^5 messages. Takes effect for messages published after the call.
  void keep_records(bool on) { keep_records_ = on; }

  /// One record per published message, in publish order; pending ones have neither
  /// delivered_s nor drop_reason yet.
  const std::vector<MessageRecord>& records() const { return records_; }
  /// Records that became final (delivered or dropped) since the last call, in the order they
  /// did (for streaming them to a StatsCsvWriter).
  std::vector<MessageRecord> take_completed_records();

  /// Summary of one direction as of the last poll. @throws std::invalid_argument for kLocal.
  transport::LinkStatistics statistics(transport::Direction direction) const;

  Link& link() { return link_; }
  const Link& link() const { return link_; }

 private:
  class Side final : public transport::Endpoint {
   public:
    Side(InMemoryLink& owner, transport::Direction outgoing) : owner_(owner), outgoing_(outgoing) {}
    bool publish(const transport::Message& message) override;
    std::vector<transport::Message> take() override;
    std::vector<transport::Message> inbox;

   private:
    InMemoryLink& owner_;
    transport::Direction outgoing_;
  };
  static constexpr std::size_t kNoRecord = static_cast<std::size_t>(-1);
  struct InFlight {
    transport::LinkFrame frame;
    std::size_t record_index;  // kNoRecord: not kept
  };

  bool publish_from(transport::Direction outgoing, const transport::Message& message);
  void poll_channel(transport::Direction direction, double now_s);

  Link link_;
  const time::Clock& clock_;
  SizeFunction size_;
  Side station_;
  Side workcell_;
  std::uint64_t next_id_ = 1;
  std::unordered_map<std::uint64_t, InFlight> in_flight_;
  std::vector<MessageRecord> records_;
  std::vector<std::size_t> completed_;
  bool keep_records_ = true;
};

}  // namespace teleprog::link
