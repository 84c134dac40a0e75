#pragma once
// Exactly-once, in-order delivery of commands over a lossy, slow link (docs/architecture.md §1; the job
// CCSDS COP-1 and TCP do): the station numbers every command, the workcell acknowledges
// cumulatively (CommandStatus::ack_seq) and selectively (an "accepted" status naming the last seq
// of a message it holds out of order), and what is not acknowledged is resent.
//
// The sender (COP-1's FOP, TCP's sender):
//  - timeouts from measured round trips (rtt_estimator.h: Jacobson/Karels; Karn: no sample from a
//    message sent more than once), counted from when the message is estimated to have left the
//    transmitter: a message waits behind the serialisation of what is queued ahead of it at the
//    link's rate, and that time is added, not guessed;
//  - exponential back-off: a message that times out although the far side answered after it left
//    was lost and goes again; when nothing was answered since (an outage, perhaps) only the oldest
//    goes, as a probe, and each probe doubles the timeout until the far side answers (a link in
//    an outage is probed, not flooded); then everything still due goes at once;
//  - a send window: a message is handed to the link only while the link's transmitter is free
//    within max_backlog_s (what is still queued here can be dropped after an error without
//    costing link time) and the bytes serialised but unacknowledged stay within the
//    bandwidth-delay product;
//  - at most one copy of a message in flight (a copy is resent only after its timeout, which
//    outlasts its round trip), and never a resend of what the far side acknowledged.
// The receiver returns every command once, in seq order, whatever the link did; while held (a
// halted workcell) it keeps what arrives until resync() says where execution continues.
// Plain step objects: no clock inside.

#include "common/transport/messages.h"
#include "common/transport/rtt_estimator.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::transport {

/// One direction of a link as a sender sees it: its rate and per-message framing.
struct LinkRate {
  double bandwidth_bps = 0;        ///< 0: unlimited
  std::size_t framing_bytes = 0;   ///< added on the wire to every message
  /// Transmitter time of a message of `payload_bytes` [s] (0 when unlimited).
  double serialisation_s(std::size_t payload_bytes) const;
};

/// The first retransmit timeout for a link of propagation round trip `round_trip_s` [s], before
/// any round trip was measured: two round trips plus 2 s of margin for jitter and the far side's
/// reply. @throws std::invalid_argument for a negative or non-finite round trip.
double initial_retransmit_timeout_s(double round_trip_s);

/// The first seq of a station that joins a mission in progress (OperatorControl kResync,
/// messages.h): the next multiple of 2^32 above the workcell's ack_seq. The station before it
/// cannot have sent 2^32 commands past what the workcell acknowledged, so nothing of it still in
/// the link is ever taken for a new station's command (the workcell discards it as old).
/// @throws std::invalid_argument when the numbering has no room left above ack_seq.
std::uint64_t join_seq(std::uint64_t workcell_ack_seq);

struct SenderConfig {
  RttConfig rtt;                 ///< timeouts (initial_rto_s: before the first measured round trip)
  LinkRate link;                 ///< the link the messages cross (pacing and the window)
  /// Transmitter time a new message may find queued ahead of it at the link [s].
  double max_backlog_s = 0.5;
};

/// A sender over `link` whose first timeout (before any measured round trip) is `initial_rto_s`;
/// the timeout's cap rises to it when it is above the default cap.
/// @throws std::invalid_argument naming `what` unless initial_rto_s is finite and > 0.
SenderConfig sender_config_for(double initial_rto_s, LinkRate link, const std::string& what);

/// Station side. Keeps every sent stream message until all its commands are acknowledged.
class CommandSender {
 public:
  /// A fixed first timeout on an unlimited link. @throws std::invalid_argument <= 0.
  explicit CommandSender(double retransmit_timeout_s);
  /// @throws std::invalid_argument for an invalid RttConfig or a negative backlog.
  explicit CommandSender(SenderConfig config);

  /// True when a message of `bytes` may be handed to the link at now_s (the send window).
  bool admits(std::size_t bytes, double now_s) const;
  /// Records a stream message of `bytes` just handed to the link at now_s. Its commands must
  /// continue the sequence. @throws std::invalid_argument when seqs are not contiguous with what
  /// was sent before.
  void on_sent(const CommandStream& message, std::size_t bytes, double now_s);
  /// Another message of `bytes` (a control) handed to the same link at now_s: it occupies the
  /// transmitter ahead of what follows.
  void on_other_sent(std::size_t bytes, double now_s);
  /// A cumulative acknowledgement received at now_s: drops every message fully covered.
  void on_ack(std::uint64_t ack_seq, double now_s);
  /// A selective acknowledgement received at now_s: the far side holds the message whose last
  /// command is `last_seq` (out of order); it is never resent.
  void on_received(std::uint64_t last_seq, double now_s);
  /// The next retransmission due at now_s within the window, marked as one (the caller gives it
  /// a new header); its copy is recorded as sent now. nullopt when none is due or admitted.
  std::optional<CommandStream> take_retransmission(double now_s);
  /// Every retransmission due at now_s within the window (take_retransmission until none).
  std::vector<CommandStream> due_for_retransmission(double now_s);
  /// The earliest time at which due_for_retransmission returns something (nullopt: nothing is
  /// unacknowledged).
  std::optional<double> next_deadline_s() const;

  std::uint64_t next_seq() const { return next_seq_; }
  std::uint64_t acked_seq() const { return acked_seq_; }
  std::size_t unacknowledged_messages() const { return pending_.size(); }
  std::uint64_t retransmissions() const { return retransmissions_; }
  const RttEstimator& rtt() const { return rtt_; }
  /// The current timeout with back-off [s].
  double rto_s() const { return rtt_.backed_off_rto_s(backoffs_); }
  /// When the link's transmitter is estimated to finish what was handed to it [s].
  double transmitter_free_s() const { return tx_free_s_; }
  /// The window: bytes that may be serialised and unacknowledged at once (0: unlimited).
  std::size_t window_bytes() const;
  /// Forgets everything unacknowledged (after an abort or a remote error discards them).
  void clear_pending();
  /// Restarts the numbering at next_seq (>= next_seq()) after commands were dropped unsent, as
  /// the operator's resume tells the workcell; everything below it counts as acknowledged.
  /// @throws std::invalid_argument when next_seq would reuse a sequence number.
  void resync(std::uint64_t next_seq);
  /// The far side lost what it held out of order (a restarted workcell): selective
  /// acknowledgements are forgotten, so those messages are resent when their timeouts expire.
  void forget_selective_acks();

 private:
  struct Pending {
    CommandStream message;
    std::size_t bytes = 0;
    double tx_end_s = 0;    // when its last copy is estimated to have left the transmitter
    double deadline_s = 0;  // when that copy counts as lost
    int copies = 0;
    bool held_far = false;  // selectively acknowledged
  };
  double record_copy(std::size_t bytes, double now_s);
  void feedback(const Pending& covered, double now_s);
  std::size_t bytes_in_pipe(double now_s) const;
  Pending* oldest_outstanding();

  SenderConfig config_;
  RttEstimator rtt_;
  std::uint64_t next_seq_ = 1;
  std::uint64_t acked_seq_ = 0;
  std::uint64_t retransmissions_ = 0;
  double tx_free_s_ = -1e300;
  int backoffs_ = 0;
  double last_feedback_s_ = -1e300;  // when the far side last acknowledged anything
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
  /// Accepts a stream message; returns the commands that became deliverable in order (none while
  /// held). Duplicates and already-delivered commands are ignored (but still acknowledged by
  /// ack_seq()).
  std::vector<Delivered> on_message(const CommandStream& message);
  /// True when the last on_message() brought nothing new (every command a duplicate).
  bool last_was_duplicate() const { return last_was_duplicate_; }
  /// Highest seq such that every command <= it was delivered.
  std::uint64_t ack_seq() const { return next_expected_ - 1; }
  std::uint64_t duplicates() const { return duplicates_; }
  /// Holds (true) or releases (false) delivery: a halted workcell keeps what arrives until the
  /// operator's resume says where execution continues.
  void hold(bool on) { held_ = on; }
  bool held() const { return held_; }
  /// Makes `next_seq` the next expected command (resynchronisation after an operator resume) and
  /// returns the commands kept below it, which will never be delivered.
  std::vector<Delivered> resync(std::uint64_t next_seq);
  /// The commands deliverable now (after a resync or a release of the hold).
  std::vector<Delivered> take_ready();
  /// Commands received but not yet deliverable (out of order or held).
  std::size_t buffered() const { return early_.size(); }

 private:
  std::uint64_t next_expected_ = 1;
  std::uint64_t duplicates_ = 0;
  bool held_ = false;
  bool last_was_duplicate_ = false;
  std::map<std::uint64_t, Delivered> early_;  // out-of-order or held commands
};

}  // namespace teleprog::transport
