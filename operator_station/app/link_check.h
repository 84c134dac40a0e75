#pragma once
// The station's link check (foundation issue): send a numbered Ping command stream through the
// link, measure each round trip from the workcell's "pong" status. A plain step object: the
// caller supplies time and carries messages.

#include "common/transport/messages.h"
#include "common/transport/reliable.h"

#include <map>
#include <string>
#include <vector>

namespace teleprog::station {

struct LinkCheckConfig {
  int pings = 5;                       ///< number of Ping commands, one stream each
  double period_s = 1.0;               ///< time between pings
  double retransmit_timeout_s = 10.0;  ///< resend an unacknowledged stream after this (first timeout)
  transport::LinkRate uplink;          ///< the uplink's rate and framing (default: unlimited)
};

class LinkCheck {
 public:
  /// @throws std::invalid_argument for pings < 1 or a non-positive period.
  explicit LinkCheck(LinkCheckConfig config);

  /// Messages to publish at now_s: the next ping when due, and retransmissions.
  std::vector<transport::Message> step(double now_s);
  /// Handles a received message (statuses complete pings; state is counted).
  void on_message(const transport::Message& message, double now_s);

  bool done() const { return static_cast<int>(round_trips_s_.size()) == config_.pings; }
  const std::vector<double>& round_trips_s() const { return round_trips_s_; }
  std::uint64_t states_received() const { return states_received_; }
  std::uint64_t retransmissions() const { return sender_.retransmissions(); }
  int pings_sent() const { return sent_; }

 private:
  LinkCheckConfig config_;
  transport::CommandSender sender_;
  int sent_ = 0;
  double next_ping_s_ = -1.0;
  std::uint64_t next_message_seq_ = 1;
  std::map<std::uint64_t, bool> answered_;  // by command seq
  std::vector<double> round_trips_s_;
  std::uint64_t states_received_ = 0;
};

/// Median of a non-empty list (sorted copy).
double median(std::vector<double> values);

}  // namespace teleprog::station
