#pragma once
// The link emulator's core, free of DDS: messages offered by either side go through the link
// model and come out when their time has come. Like a space-link gateway it carries each
// message as its link frame (common/transport/link_frame.h: a command stream packed by the
// compact codec) and decodes the frame on the far side. Thread-safe: DDS listener threads offer,
// one scheduler thread releases. Mission time comes from an injected clock.

#include "common/time/clock.h"
#include "common/transport/link_frame.h"
#include "link_emulator/link/channel.h"
#include "link_emulator/link/gateway.h"
#include "link_emulator/link/stats.h"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace teleprog::link_emulator {

class Emulator {
 public:
  /// Bytes a message occupies on the link (its link frame's size, e.g. dds::link_frame_size).
  using SizeFunction = std::function<std::size_t(const transport::Message&)>;
  /// Delivers a message to the side `direction` leads to (uplink: to the workcell).
  using Deliver = std::function<void(transport::Direction, const transport::Message&)>;

  Emulator(const link::LinkProfile& profile, std::uint64_t seed, const time::Clock& clock,
           SizeFunction size);

  /// Offers a message received from one side. Local topics are ignored (returns false).
  /// @throws std::invalid_argument (naming the field) for a command stream that does not fit a
  ///   link frame (transport::pack_for_link); nothing is sent then.
  bool offer(const transport::Message& message);

  /// Releases everything due now through `deliver` (called without the lock held), then waits
  /// until the next event or `max_wait_s`, whichever is first, or until offer() wakes it.
  void run_once(const Deliver& deliver, double max_wait_s);

  /// Records that became final since the last call (for the --stats CSV).
  std::vector<link::MessageRecord> take_completed_records();
  /// Marks everything still in flight as not delivered ("in_flight_at_shutdown") and returns
  /// those records, so nothing is silently lost from the statistics.
  std::vector<link::MessageRecord> shutdown();

  transport::LinkStatistics statistics(transport::Direction direction) const;
  const link::LinkProfile& profile() const { return link_.profile(); }

 private:
  struct InFlight {
    transport::LinkFrame frame;
    std::size_t record;
  };
  double now_locked();

  link::Link link_;
  const time::Clock& clock_;
  SizeFunction size_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  double last_now_s_ = 0;
  std::uint64_t next_id_ = 1;
  std::unordered_map<std::uint64_t, InFlight> in_flight_;
  std::vector<link::MessageRecord> records_;
  std::vector<std::size_t> completed_;
};

}  // namespace teleprog::link_emulator
