#pragma once
// The station's supervisor (seed §4.9, §4.10, §2.2): sends the generated command streams, tracks
// every command (queued, sent, accepted, started, done, failed, rejected, discarded) and reacts to
// remote errors. Two policies:
//  - teleprogramming: every stream is sent as soon as it is submitted, never waiting (§4.10);
//  - move-and-wait: one elementary command at a time, the next only after the previous one's
//    result came back (the seed's §2.2 baseline).
// On a remote failure the supervisor halts: nothing new is sent, everything after the failed
// command is marked dropped (the workcell discards it too), and the error is handed to the
// operator side (alert, freeze, rollback) until resume() or abort().
// A plain step object over transport messages: the caller supplies time and carries messages.

#include "common/lang/ast.h"
#include "common/transport/messages.h"
#include "common/transport/reliable.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::supervisor {

enum class Policy { kTeleprogramming, kMoveAndWait };
const char* policy_name(Policy policy);
/// "teleprogramming" or "move-and-wait". @throws std::invalid_argument naming the value otherwise.
Policy policy_from_name(const std::string& name);

enum class CommandState {
  kQueued,     ///< submitted, not yet sent (move-and-wait only)
  kSent,
  kAccepted,
  kStarted,
  kDone,
  kFailed,
  kRejected,
  kDiscarded,  ///< the workcell discarded it after an earlier failure
  kDropped,    ///< dropped by the station after a failure (never sent, or sent and discarded)
};
const char* state_name(CommandState state);
bool is_final(CommandState state);

struct TrackedCommand {
  std::uint64_t seq = 0;
  std::uint64_t stream_id = 0;
  std::uint32_t index_in_stream = 0;
  /// The command as submitted; once sent, only its op, seq and position (the sender keeps the
  /// wire copy a resend needs).
  lang::Command command;
  CommandState state = CommandState::kQueued;
  double submitted_s = 0, sent_s = -1, started_s = -1, finished_s = -1;
  std::string termination;
  std::string reason;
  transport::PoseValue achieved_pose;
};

/// What the operator needs to know about a remote failure (§4.8).
struct RemoteError {
  std::uint64_t stream_id = 0;
  std::uint64_t seq = 0;
  std::string op;          ///< the construct that failed, e.g. "Move"
  std::string reason;
  transport::PoseValue X_WE;             ///< measured pose at the failure
  std::array<double, 6> wrench_E{};      ///< measured wrench at the failure
  std::vector<std::uint64_t> dropped;    ///< seqs that will not run
  double detected_s = 0;                 ///< mission time the station learned of it
  bool inferred = false;                 ///< learned from a WorkcellState (status and alert lost)
};

/// What the supervisor keeps of the commands it folded out of its history
/// (SupervisorConfig::history_limit): final commands from the front, summed.
struct FoldedHistory {
  std::uint64_t commands = 0;     ///< folded
  std::uint64_t through_seq = 0;  ///< the last folded seq (0: none)
  double last_finished_s = -1;    ///< the latest finish among them (-1: none)
  /// The elementary motions among them (is_elementary_motion): done, failed, and the summed
  /// started -> finished time of those of them with both.
  std::uint64_t motions_done = 0, motions_failed = 0, motions_timed = 0;
  double motion_time_s = 0;
};

struct SupervisorConfig {
  Policy policy = Policy::kTeleprogramming;
  /// The first retransmit timeout, before a round trip was measured [s] (retransmit_timeout_for);
  /// afterwards the timeout follows the measured round trips (transport/reliable.h).
  double retransmit_timeout_s = 10.0;
  std::string source = "station";
  /// Wire size of a message (for the uplink byte count, the pacing and the send window); defaults
  /// to the transport estimate.
  std::function<std::size_t(const transport::Message&)> wire_size;
  /// The uplink's rate and framing (the profile's): streams are paced to it and their timeouts
  /// count from when they leave its transmitter. Default: unlimited.
  transport::LinkRate uplink;
  /// A ping goes up after this long without any other message [s], so that the workcell's
  /// link-loss watchdog (RunnerOptions::watchdog_s, well above it) hears the station. 0: none.
  double heartbeat_s = 0.0;
  /// Keep at least this many of the newest commands in commands(); once twice as many are kept,
  /// the final ones before them (done, or dropped before a resume) are folded into folded(), so
  /// that a mission of any length keeps a bounded record. 0: keep every command.
  std::size_t history_limit = 0;
};

struct SupervisorStats {
  std::uint64_t commands_sent = 0;     ///< distinct commands sent (retransmissions excluded)
  std::uint64_t streams_sent = 0;      ///< distinct stream messages sent
  std::uint64_t commands_executed = 0; ///< done
  std::uint64_t errors_detected = 0;   ///< failed or rejected
  std::uint64_t recoveries = 0;        ///< resumes after an error followed by a done command
  std::uint64_t retransmissions = 0;
  std::uint64_t statuses_inferred = 0; ///< done commands learned from WorkcellState (status lost)
  std::uint64_t uplink_bytes = 0;      ///< every stream and control message sent, resends too
  std::uint64_t stream_bytes = 0;      ///< the distinct stream messages' bytes (resends excluded)
  double mean_command_duration_s = 0;  ///< over done commands with a start time
  double mean_commands_between_errors = 0;  ///< executed / max(1, errors) (the seed's n)
};

class Supervisor {
 public:
  /// @throws std::invalid_argument on a non-positive retransmit timeout.
  explicit Supervisor(SupervisorConfig config);

  /// Queues the commands of one stream (§8: a contact change or the maximum time closes it).
  /// Sequence numbers are assigned here. Returns the stream id, or 0 when halted (the commands
  /// are not taken: the operator must replan after the error).
  std::uint64_t submit(std::vector<lang::Command> commands, double now_s);

  /// Messages to publish at now_s: new streams as the policy allows, and retransmissions.
  std::vector<transport::Message> step(double now_s);
  /// The earliest time >= now_s at which step() may send something without a new message or
  /// submission: now_s when something can go out, else the next retransmission (nullopt:
  /// nothing is due until a message arrives). For executors that jump idle time.
  std::optional<double> next_event_s(double now_s) const;
  /// Handles a downlink message: statuses, and workcell states (whose last_done_seq completes
  /// commands whose status was lost on a lossy downlink); other topics are ignored here.
  void on_message(const transport::Message& message, double now_s);

  /// True while a remote error waits for the operator's resume or abort.
  bool halted() const { return halted_; }
  /// The newest remote error not yet taken (once each).
  std::optional<RemoteError> take_error();
  /// An error waits to be taken.
  bool pending_error() const { return pending_error_.has_value(); }
  /// The operator's resume: the workcell resynchronises to the next sequence number and executes
  /// again. Returns the control message to send. @throws std::logic_error when not halted.
  transport::OperatorControl resume(double now_s);
  /// Abort: drops everything queued and in flight, halts the workcell for good.
  transport::OperatorControl abort(double now_s);
  /// A (re)started station asks to join the mission in progress (OperatorControl kResync,
  /// messages.h; `incarnation` increases across restarts); counted as uplink. The caller repeats
  /// it until the workcell's answer comes, then calls join().
  transport::OperatorControl join_request(std::uint64_t incarnation, double now_s);
  /// Joins the mission at the workcell's ack_seq: the numbering starts at
  /// transport::join_seq(ack_seq), and the returned resume says so to the workcell (resent like
  /// any resume until a command after it is acknowledged).
  /// @throws std::logic_error once a command was submitted.
  transport::OperatorControl join(std::uint64_t workcell_ack_seq, double now_s);
  /// The seq the next submitted command gets.
  std::uint64_t next_seq() const { return next_seq_; }
  /// The workcell acknowledged a seq this supervisor never gave (WorkcellState::ack_seq): the
  /// mission in progress is another station's.
  bool numbered_elsewhere(const transport::WorkcellState& state) const { return state.ack_seq >= next_seq_; }

  /// Every command submitted has a final state.
  bool idle() const;
  /// seq of the last command confirmed done (0: none); its achieved pose is the remote's state.
  std::uint64_t last_done_seq() const { return last_done_seq_; }
  double last_done_s() const { return last_done_s_; }
  /// The commands kept (SupervisorConfig::history_limit), in seq order.
  const std::vector<TrackedCommand>& commands() const { return commands_; }
  /// What is left of the commands folded out of commands().
  const FoldedHistory& folded() const { return folded_; }
  const TrackedCommand* find(std::uint64_t seq) const;
  SupervisorStats stats() const;
  const SupervisorConfig& config() const { return config_; }

 private:
  TrackedCommand* find_mutable(std::uint64_t seq);
  std::vector<transport::Message> send_next(double now_s);
  /// The policy lets the next unsent command go now.
  bool can_send() const;
  std::size_t message_count(std::size_t first) const;
  transport::CommandStream make_message(std::size_t first, std::size_t count, double now_s) const;
  void commit_sent(transport::CommandStream& message, std::size_t count, std::size_t bytes, double now_s);
  std::size_t count_uplink(const transport::Message& message);
  void resend_resume_if_lost(const transport::CommandStatus& status, double now_s);
  /// The resume still matters: commands after it were sent and none of them is acknowledged.
  bool resume_unconfirmed() const;
  void resend_resume_if_due(double now_s);
  void send_resume_copy(double now_s);
  /// A control message, counted as sent on the uplink now.
  transport::OperatorControl send_control(transport::OperatorControl::Kind kind, std::uint64_t stream_id,
                                          std::uint64_t seq, double now_s);
  /// A resume at next_seq_, sent now and kept for resends.
  transport::OperatorControl send_resume(double now_s);
  void heartbeat(std::vector<transport::Message>& out, double now_s);
  void infer_failure(const transport::WorkcellState& state, double now_s);
  void on_failure(const transport::CommandStatus& status, double now_s);
  void on_state(const transport::WorkcellState& state, double now_s);
  void drop_unfinished_after(std::uint64_t seq, std::vector<std::uint64_t>* dropped);
  /// A command became done at finished_s (the counters the report reads).
  void count_done(TrackedCommand& c, double now_s);
  /// Folds the final commands before the newest history_limit once twice as many are kept.
  void fold_history();

  SupervisorConfig config_;
  transport::CommandSender sender_;
  std::vector<TrackedCommand> commands_;  // in seq order; seq = index + first seq of the run
  std::size_t next_unsent_ = 0;           // index into commands_
  std::uint64_t next_seq_ = 1;
  std::uint64_t next_stream_id_ = 1;
  std::uint64_t next_message_seq_ = 1;
  std::uint64_t last_done_seq_ = 0;
  double last_done_s_ = -1;
  bool halted_ = false;
  bool aborted_ = false;
  bool recovering_ = false;
  std::optional<transport::OperatorControl> resume_;  // the last resume, until the workcell acts on it
  double resume_resend_s_ = -1;                       // no resend of it before this time
  int resume_backoffs_ = 0;                           // its resends so far (each doubles the wait)
  std::vector<transport::OperatorControl> pending_controls_;  // for the next step()
  double last_sent_s_ = -1;  // when the last uplink message went (the heartbeat)
  std::optional<RemoteError> pending_error_;
  SupervisorStats stats_;
  double done_time_s_ = 0;          // summed started -> done times of the done commands
  std::uint64_t done_timed_ = 0;    // how many of them had both
  std::uint64_t resumed_at_seq_ = 0;  // the last resume's seq: what failed before it is recovered
  FoldedHistory folded_;
};

/// The first retransmit timeout for a link of round trip `round_trip_s` [s], before any round trip
/// was measured: two round trips plus 2 s of margin for jitter and the workcell's reply (what is
/// queued ahead of a message is added per message at the link's rate). The timeout when the link
/// is unknown is SupervisorConfig's default.
/// @throws std::invalid_argument for a negative or non-finite round trip.
double retransmit_timeout_for(double round_trip_s);

/// True for the constructs that move the robot or the gripper (the "elementary commands" of §2.2
/// that move-and-wait waits for): Move, Slide, Pivot, Grasp, Release, Insert.
bool is_elementary_motion(lang::Op op);

}  // namespace teleprog::supervisor
