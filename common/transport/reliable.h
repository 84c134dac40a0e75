#pragma once
// Exactly-once, in-order delivery of commands over a lossy link (docs/architecture.md §1; the role
// CCSDS COP-1 plays on real space links): the station numbers every command, the workcell
// acknowledges cumulatively (CommandStatus::ack_seq), and unacknowledged stream messages are
// resent after a timeout derived from the link's round trip. Plain step objects: no clock inside.

#include "common/transport/messages.h"

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace teleprog::transport {

/// Station side. Keeps every sent stream message until all its commands are acknowledged.
class CommandSender {
 public:
  /// @param retransmit_timeout_s time after a (re)send with no acknowledgement before resending;
  ///        use about 2 x one-way delay + serialisation + margin. @throws std::invalid_argument <= 0.
  explicit CommandSender(double retransmit_timeout_s);

  /// Records a stream message just published at now_s. Its commands must continue the sequence.
  /// @throws std::invalid_argument when seqs are not contiguous with what was sent before.
  void on_sent(const CommandStream& message, double now_s);
  /// Processes a cumulative acknowledgement: drops every message fully covered by ack_seq.
  void on_ack(std::uint64_t ack_seq);
  /// Messages whose timeout expired at now_s, marked as retransmissions; their timers restart.
  std::vector<CommandStream> due_for_retransmission(double now_s);
  /// The earliest time at which due_for_retransmission returns something (nullopt: nothing is
  /// unacknowledged).
  std::optional<double> next_deadline_s() const;

  std::uint64_t next_seq() const { return next_seq_; }
  std::uint64_t acked_seq() const { return acked_seq_; }
  std::size_t unacknowledged_messages() const { return pending_.size(); }
  std::uint64_t retransmissions() const { return retransmissions_; }
  /// Forgets everything unacknowledged (after an abort or a remote error discards them).
  void clear_pending();
  /// Restarts the numbering at next_seq (>= next_seq()) after commands were dropped unsent, as
  /// the operator's resume tells the workcell; everything below it counts as acknowledged.
  /// @throws std::invalid_argument when next_seq would reuse a sequence number.
  void resync(std::uint64_t next_seq);

 private:
  struct Pending {
    CommandStream message;
    double deadline_s;
  };
  double timeout_s_;
  std::uint64_t next_seq_ = 1;
  std::uint64_t acked_seq_ = 0;
  std::uint64_t retransmissions_ = 0;
  std::map<std::uint64_t, Pending> pending_;  // keyed by last seq of the message
};

/// Workcell side. Returns each command once, in seq order, whatever the link did to the messages.
class CommandReceiver {
 public:
  struct Delivered {
    std::uint64_t stream_id;
    std::uint32_t index_in_stream;
    WireCommand command;
  };
  /// Accepts a stream message; returns the commands that became deliverable in order. Duplicates
  /// and already-delivered commands are ignored (but still acknowledged by ack_seq()).
  std::vector<Delivered> on_message(const CommandStream& message);
  /// Highest seq such that every command <= it was delivered.
  std::uint64_t ack_seq() const { return next_expected_ - 1; }
  std::uint64_t duplicates() const { return duplicates_; }
  /// Makes `next_seq` the next expected command (resynchronisation after an operator resume).
  void resync(std::uint64_t next_seq);

 private:
  std::uint64_t next_expected_ = 1;
  std::uint64_t duplicates_ = 0;
  std::map<std::uint64_t, Delivered> early_;  // out-of-order commands waiting for a gap to fill
};

}  // namespace teleprog::transport
