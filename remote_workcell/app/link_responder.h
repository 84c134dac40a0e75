#pragma once
// The workcell's side of the link check: acknowledges every command stream (cumulative ack_seq),
// answers each Ping once with a "pong" status, and publishes sparse state at a fixed rate.
// Plain step object; commands other than Ping are rejected until the interpreter exists.

#include "common/transport/messages.h"
#include "common/transport/reliable.h"

#include <vector>

namespace teleprog::workcell {

class LinkResponder {
 public:
  /// @param state_period_s time between WorkcellState messages. @throws std::invalid_argument <= 0.
  explicit LinkResponder(double state_period_s);

  /// Handles an uplink message; returns the statuses to send back.
  std::vector<transport::Message> on_message(const transport::Message& message, double now_s);
  /// Periodic output (state) due at now_s.
  std::vector<transport::Message> step(double now_s);

  std::uint64_t pings_answered() const { return pings_; }

 private:
  transport::CommandStatus make_status(const transport::CommandReceiver::Delivered& d, double now_s,
                                       double echo_s);
  double state_period_s_;
  double next_state_s_ = -1.0;
  transport::CommandReceiver receiver_;
  std::uint64_t status_seq_ = 1;
  std::uint64_t state_seq_ = 1;
  std::uint64_t pings_ = 0;
  std::uint64_t last_seq_ = 0;
};

}  // namespace teleprog::workcell
