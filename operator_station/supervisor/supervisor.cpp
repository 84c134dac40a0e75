#include "operator_station/supervisor/supervisor.h"

#include "common/lang/wire.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teleprog::supervisor {

using transport::CommandStatus;

const char* policy_name(Policy policy) {
  return policy == Policy::kTeleprogramming ? "teleprogramming" : "move-and-wait";
}

Policy policy_from_name(const std::string& name) {
  if (name == "teleprogramming") return Policy::kTeleprogramming;
  if (name == "move-and-wait") return Policy::kMoveAndWait;
  throw std::invalid_argument("unknown policy '" + name +
                              "' (expected teleprogramming or move-and-wait)");
}

const char* state_name(CommandState state) {
  switch (state) {
    case CommandState::kQueued: return "queued";
    case CommandState::kSent: return "sent";
    case CommandState::kAccepted: return "accepted";
    case CommandState::kStarted: return "started";
    case CommandState::kDone: return "done";
    case CommandState::kFailed: return "failed";
    case CommandState::kRejected: return "rejected";
    case CommandState::kDiscarded: return "discarded";
    case CommandState::kDropped: return "dropped";
  }
  return "unknown";
}

bool is_final(CommandState state) {
  return state == CommandState::kDone || state == CommandState::kFailed ||
         state == CommandState::kRejected || state == CommandState::kDiscarded ||
         state == CommandState::kDropped;
}

double retransmit_timeout_for(double round_trip_s) { return transport::initial_retransmit_timeout_s(round_trip_s); }

bool is_elementary_motion(lang::Op op) {
  switch (op) {
    case lang::Op::kMove:
    case lang::Op::kSlide:
    case lang::Op::kPivot:
    case lang::Op::kGrasp:
    case lang::Op::kRelease:
    case lang::Op::kInsert: return true;
    default: return false;
  }
}

namespace {

transport::SenderConfig sender_config(const SupervisorConfig& c) {
  return transport::sender_config_for(c.retransmit_timeout_s, c.uplink, "SupervisorConfig.retransmit_timeout_s");
}

/// Sent: the sender keeps the wire copy a resend needs; the tracked command keeps what the report
/// and the display read (op, seq), so that a long mission does not keep every argument twice.
void release_arguments(lang::Command& c) {
  lang::Command kept;
  kept.op = c.op;
  kept.seq = c.seq;
  kept.pos = c.pos;
  c = std::move(kept);
}

}  // namespace

Supervisor::Supervisor(SupervisorConfig config)
    : config_(std::move(config)), sender_(sender_config(config_)) {
  if (!config_.wire_size) config_.wire_size = &transport::estimate_wire_size;
}

std::uint64_t Supervisor::submit(std::vector<lang::Command> commands, double now_s) {
  if (halted_ || aborted_ || commands.empty()) return 0;
  const std::uint64_t stream_id = next_stream_id_++;
  std::uint32_t index = 0;
  for (auto& command : commands) {
    TrackedCommand tracked;
    tracked.seq = next_seq_++;
    tracked.stream_id = stream_id;
    tracked.index_in_stream = index++;
    command.seq = tracked.seq;
    tracked.command = std::move(command);
    tracked.submitted_s = now_s;
    commands_.push_back(std::move(tracked));
  }
  return stream_id;
}

TrackedCommand* Supervisor::find_mutable(std::uint64_t seq) {
  if (commands_.empty() || seq < commands_.front().seq) return nullptr;
  const std::size_t index = seq - commands_.front().seq;
  return index < commands_.size() ? &commands_[index] : nullptr;
}

const TrackedCommand* Supervisor::find(std::uint64_t seq) const {
  return const_cast<Supervisor*>(this)->find_mutable(seq);
}

transport::CommandStream Supervisor::make_message(std::size_t first, std::size_t count, double now_s) const {
  transport::CommandStream message;
  message.header = {config_.source, next_message_seq_, now_s};
  message.stream_id = commands_[first].stream_id;
  message.first_seq = commands_[first].seq;
  for (std::size_t i = first; i < first + count; ++i) message.commands.push_back(lang::to_wire(commands_[i].command));
  // A stream closes with its last command; move-and-wait sends a stream piecewise.
  const std::size_t last = first + count - 1;
  message.closes_stream =
      last + 1 >= commands_.size() || commands_[last + 1].stream_id != commands_[last].stream_id;
  return message;
}

std::size_t Supervisor::count_uplink(const transport::Message& message) {
  const std::size_t bytes = config_.wire_size(message);
  stats_.uplink_bytes += bytes;
  last_sent_s_ = std::max(last_sent_s_, transport::header_of(message).sent_s);
  return bytes;
}

std::size_t Supervisor::message_count(std::size_t first) const {
  // One message: up to the end of the stream (teleprogramming) or up to and including the next
  // elementary motion (move-and-wait), at most kMaxCommandsPerMessage commands.
  std::size_t count = 0;
  const std::uint64_t stream_id = commands_[first].stream_id;
  while (first + count < commands_.size() && count < transport::kMaxCommandsPerMessage &&
         commands_[first + count].stream_id == stream_id) {
    ++count;
    if (config_.policy == Policy::kMoveAndWait && is_elementary_motion(commands_[first + count - 1].command.op)) break;
  }
  return count;
}

void Supervisor::commit_sent(transport::CommandStream& message, std::size_t count, std::size_t bytes, double now_s) {
  ++next_message_seq_;
  for (std::size_t i = next_unsent_; i < next_unsent_ + count; ++i) {
    commands_[i].state = CommandState::kSent;
    commands_[i].sent_s = now_s;
    release_arguments(commands_[i].command);
  }
  sender_.on_sent(message, bytes, now_s);
  // The resume's timer runs from the first stream that needs it: what the workcell executes
  // after the resume shows (ack_seq) that the resume took effect.
  if (resume_ && message.first_seq == resume_->seq) resume_resend_s_ = std::max(resume_resend_s_, now_s + sender_.rto_s());
  stats_.commands_sent += count;
  ++stats_.streams_sent;
  stats_.uplink_bytes += bytes;
  stats_.stream_bytes += bytes;
  last_sent_s_ = now_s;
  next_unsent_ += count;
}

std::vector<transport::Message> Supervisor::send_next(double now_s) {
  std::vector<transport::Message> out;
  while (next_unsent_ < commands_.size()) {
    if (config_.policy == Policy::kMoveAndWait) {
      // Wait until every command sent so far has its result.
      for (std::size_t i = 0; i < next_unsent_; ++i) {
        if (!is_final(commands_[i].state)) return out;
      }
    }
    const std::size_t count = message_count(next_unsent_);
    auto message = make_message(next_unsent_, count, now_s);
    const std::size_t bytes = config_.wire_size(message);
    if (!sender_.admits(bytes, now_s)) return out;  // the window: it waits here, not at the link
    commit_sent(message, count, bytes, now_s);
    out.emplace_back(std::move(message));
    if (config_.policy == Policy::kMoveAndWait) return out;
  }
  return out;
}

bool Supervisor::can_send() const {
  if (halted_ || aborted_ || next_unsent_ >= commands_.size()) return false;
  if (config_.policy != Policy::kMoveAndWait) return true;
  for (std::size_t i = 0; i < next_unsent_; ++i) {
    if (!is_final(commands_[i].state)) return false;
  }
  return true;
}

std::optional<double> Supervisor::next_event_s(double now_s) const {
  if (can_send() || !pending_controls_.empty()) return now_s;
  std::optional<double> deadline = sender_.next_deadline_s();
  if (resume_unconfirmed()) deadline = std::min(deadline.value_or(resume_resend_s_), resume_resend_s_);
  if (deadline) return std::max(now_s, *deadline);
  return std::nullopt;
}

std::vector<transport::Message> Supervisor::step(double now_s) {
  std::vector<transport::Message> out;
  resend_resume_if_due(now_s);  // before what follows it: the workcell needs it first
  for (auto& c : pending_controls_) out.emplace_back(std::move(c));
  pending_controls_.clear();
  // What was lost goes first: the workcell executes in order and waits for it.
  while (auto resend = sender_.take_retransmission(now_s)) {
    resend->header = {config_.source, next_message_seq_++, now_s};
    out.emplace_back(std::move(*resend));
    count_uplink(out.back());
  }
  if (!halted_ && !aborted_) {
    for (auto& m : send_next(now_s)) out.push_back(std::move(m));
  }
  heartbeat(out, now_s);
  stats_.retransmissions = sender_.retransmissions();
  fold_history();
  return out;
}

void Supervisor::heartbeat(std::vector<transport::Message>& out, double now_s) {
  if (last_sent_s_ < 0) last_sent_s_ = now_s;  // the first step
  if (!(config_.heartbeat_s > 0) || now_s - last_sent_s_ < config_.heartbeat_s) return;
  transport::OperatorControl ping;
  ping.header = {config_.source, next_message_seq_++, now_s};
  ping.kind = transport::OperatorControl::Kind::kPing;
  sender_.on_other_sent(count_uplink(ping), now_s);
  out.emplace_back(std::move(ping));
  last_sent_s_ = now_s;
}

void Supervisor::drop_unfinished_after(std::uint64_t seq, std::vector<std::uint64_t>* dropped) {
  for (auto& c : commands_) {
    if (c.seq > seq && !is_final(c.state)) {
      c.state = CommandState::kDropped;
      if (dropped != nullptr) dropped->push_back(c.seq);
    }
  }
  next_unsent_ = commands_.size();
}

void Supervisor::on_failure(const CommandStatus& status, double now_s) {
  ++stats_.errors_detected;
  if (halted_) return;  // one error at a time: the first one stops everything after it
  halted_ = true;
  recovering_ = false;
  RemoteError error;
  error.stream_id = status.stream_id;
  error.seq = status.seq;
  if (const auto* c = find(status.seq)) error.op = lang::op_name(c->command.op);
  error.reason = status.reason;
  error.X_WE = status.achieved_pose;
  error.wrench_E = status.wrench_E;
  error.detected_s = now_s;
  drop_unfinished_after(status.seq, &error.dropped);
  sender_.clear_pending();
  pending_error_ = std::move(error);
}

void Supervisor::on_state(const transport::WorkcellState& state, double now_s) {
  // The workcell executes in order and halts at a failure, so every command up to its
  // last_done_seq that is still open here finished: its status was lost on the downlink.
  for (auto& c : commands_) {
    if (c.seq > state.last_done_seq) break;
    if (c.state == CommandState::kSent || c.state == CommandState::kAccepted ||
        c.state == CommandState::kStarted) {
      c.termination = "inferred from workcell state (status lost)";
      ++stats_.statuses_inferred;
      count_done(c, now_s);
    }
  }
  sender_.on_ack(std::min(state.last_done_seq, sender_.next_seq() - 1), now_s);
  infer_failure(state, now_s);
}

void Supervisor::infer_failure(const transport::WorkcellState& state, double now_s) {
  // A workcell in error halts at the command after its last done one. If that command is still
  // open here, its failed status and the alert were both lost (lossy links): fail it from the
  // state. A state from before a resume names a command that is already final here.
  if (state.controller != transport::WorkcellState::Controller::kError || halted_ || aborted_) return;
  TrackedCommand* c = find_mutable(state.last_done_seq + 1);
  if (c == nullptr || !(c->state == CommandState::kSent || c->state == CommandState::kAccepted ||
                        c->state == CommandState::kStarted)) {
    return;
  }
  CommandStatus failed;
  failed.stream_id = c->stream_id;
  failed.seq = c->seq;
  failed.state = CommandStatus::State::kFailed;
  failed.reason = "failed at the remote (inferred from the workcell state: status and alert lost)";
  failed.achieved_pose = state.X_WE;
  failed.wrench_E = state.wrench_E;
  c->state = CommandState::kFailed;
  c->finished_s = now_s;
  c->reason = failed.reason;
  c->achieved_pose = failed.achieved_pose;
  ++stats_.statuses_inferred;
  on_failure(failed, now_s);
  if (pending_error_) pending_error_->inferred = true;
}

void Supervisor::on_message(const transport::Message& message, double now_s) {
  if (const auto* state = std::get_if<transport::WorkcellState>(&message)) {
    on_state(*state, now_s);
    return;
  }
  if (const auto* alert = std::get_if<transport::Alert>(&message); alert && alert->code == "workcell_restarted") {
    sender_.forget_selective_acks();  // what it held out of order is gone: resend on timeout
    return;
  }
  const auto* status = std::get_if<CommandStatus>(&message);
  if (status == nullptr) return;
  sender_.on_ack(status->ack_seq, now_s);
  // "Accepted" beyond the cumulative acknowledgement: the workcell holds that message out of order.
  if (status->state == CommandStatus::State::kAccepted && status->seq > status->ack_seq) {
    sender_.on_received(status->seq, now_s);
  }
  resend_resume_if_lost(*status, now_s);
  TrackedCommand* c = find_mutable(status->seq);
  if (c == nullptr || is_final(c->state)) return;  // an ack-only status, or a late duplicate
  switch (status->state) {
    case CommandStatus::State::kAccepted:
      if (c->state == CommandState::kSent) c->state = CommandState::kAccepted;
      break;
    case CommandStatus::State::kStarted:
      c->state = CommandState::kStarted;
      c->started_s = now_s;
      break;
    case CommandStatus::State::kDone:
      c->termination = status->termination;
      c->achieved_pose = status->achieved_pose;
      count_done(*c, now_s);
      if (recovering_) {
        ++stats_.recoveries;
        recovering_ = false;
      }
      break;
    case CommandStatus::State::kFailed:
    case CommandStatus::State::kRejected:
      c->state = status->state == CommandStatus::State::kFailed ? CommandState::kFailed
                                                                : CommandState::kRejected;
      c->finished_s = now_s;
      c->reason = status->reason;
      c->achieved_pose = status->achieved_pose;
      on_failure(*status, now_s);
      break;
    case CommandStatus::State::kDiscarded:
      c->state = CommandState::kDiscarded;
      c->finished_s = now_s;
      break;
  }
}

std::optional<RemoteError> Supervisor::take_error() {
  std::optional<RemoteError> out;
  out.swap(pending_error_);
  return out;
}

transport::OperatorControl Supervisor::resume(double now_s) {
  if (!halted_) throw std::logic_error("resume without a remote error to resume from");
  halted_ = false;
  recovering_ = true;
  return send_resume(now_s);
}

transport::OperatorControl Supervisor::send_control(transport::OperatorControl::Kind kind, std::uint64_t stream_id,
                                                    std::uint64_t seq, double now_s) {
  transport::OperatorControl control;
  control.header = {config_.source, next_message_seq_++, now_s};
  control.kind = kind;
  control.stream_id = stream_id;
  control.seq = seq;
  sender_.on_other_sent(count_uplink(control), now_s);
  return control;
}

void Supervisor::count_done(TrackedCommand& c, double now_s) {
  c.state = CommandState::kDone;
  c.finished_s = now_s;
  ++stats_.commands_executed;
  if (c.started_s >= 0) {
    done_time_s_ += c.finished_s - c.started_s;
    ++done_timed_;
  }
  if (c.seq > last_done_seq_) {
    last_done_seq_ = c.seq;
    last_done_s_ = now_s;
  }
}

void Supervisor::fold_history() {
  const std::size_t limit = config_.history_limit;
  if (limit == 0 || commands_.size() < 2 * limit) return;
  std::size_t n = 0;
  for (; n + limit < commands_.size() && n < next_unsent_; ++n) {
    const TrackedCommand& c = commands_[n];
    const bool recovered = c.seq < resumed_at_seq_;  // failed or dropped, and resumed after
    if (!is_final(c.state) || !(c.state == CommandState::kDone || recovered)) break;
    ++folded_.commands;
    folded_.through_seq = c.seq;
    folded_.last_finished_s = std::max(folded_.last_finished_s, c.finished_s);
    if (!is_elementary_motion(c.command.op)) continue;
    const bool failed = c.state == CommandState::kFailed;
    folded_.motions_failed += failed ? 1 : 0;
    folded_.motions_done += c.state == CommandState::kDone ? 1 : 0;
    if ((failed || c.state == CommandState::kDone) && c.started_s >= 0 && c.finished_s >= c.started_s) {
      folded_.motion_time_s += c.finished_s - c.started_s;
      ++folded_.motions_timed;
    }
  }
  commands_.erase(commands_.begin(), commands_.begin() + static_cast<std::ptrdiff_t>(n));
  next_unsent_ -= n;
}

transport::OperatorControl Supervisor::send_resume(double now_s) {
  sender_.resync(next_seq_);
  resumed_at_seq_ = next_seq_;
  const transport::OperatorControl control = send_control(transport::OperatorControl::Kind::kResume, 0, next_seq_, now_s);
  resume_ = control;
  resume_resend_s_ = now_s + sender_.rto_s();
  resume_backoffs_ = 0;
  return control;
}

bool Supervisor::resume_unconfirmed() const {
  return resume_ && sender_.next_seq() > resume_->seq && sender_.acked_seq() < resume_->seq;
}

void Supervisor::resend_resume_if_due(double now_s) {
  // A halted workcell holds what follows the resume and acknowledges none of it (a held copy
  // only selectively, and that once), so nothing else would ever bring a lost resume back:
  // it is resent on its own timer, backing off, until a command after it is acknowledged.
  if (resume_ && sender_.acked_seq() >= resume_->seq) resume_.reset();
  if (!resume_unconfirmed() || now_s < resume_resend_s_) return;
  send_resume_copy(now_s);
}

void Supervisor::send_resume_copy(double now_s) {
  transport::OperatorControl again = *resume_;
  again.header = {config_.source, next_message_seq_++, now_s};
  sender_.on_other_sent(count_uplink(again), now_s);
  ++resume_backoffs_;
  resume_resend_s_ = now_s + sender_.rtt().backed_off_rto_s(resume_backoffs_);
  pending_controls_.push_back(again);
}

void Supervisor::resend_resume_if_lost(const CommandStatus& status, double now_s) {
  if (!resume_) return;
  if (status.ack_seq >= resume_->seq) {
    resume_.reset();  // the workcell resynchronised and delivers what follows the resume
    return;
  }
  // A halted workcell holds what it receives and acknowledges a copy it already holds: a
  // command sent after the resume, held, means the resume was lost (or overtaken).
  const bool held_after_resume = status.state == CommandStatus::State::kAccepted && status.seq >= resume_->seq;
  if (!held_after_resume || now_s < resume_resend_s_) return;
  send_resume_copy(now_s);
}

transport::OperatorControl Supervisor::abort(double now_s) {
  aborted_ = true;
  halted_ = true;
  drop_unfinished_after(0, nullptr);
  sender_.clear_pending();
  resume_.reset();
  return send_control(transport::OperatorControl::Kind::kAbort, 0, next_seq_, now_s);
}

transport::OperatorControl Supervisor::join_request(std::uint64_t incarnation, double now_s) {
  return send_control(transport::OperatorControl::Kind::kResync, incarnation, 0, now_s);
}

transport::OperatorControl Supervisor::join(std::uint64_t workcell_ack_seq, double now_s) {
  if (!commands_.empty()) throw std::logic_error("Supervisor::join: commands were submitted already");
  next_seq_ = transport::join_seq(workcell_ack_seq);
  return send_resume(now_s);
}

bool Supervisor::idle() const {
  return std::all_of(commands_.begin(), commands_.end(),
                     [](const TrackedCommand& c) { return is_final(c.state); });
}

SupervisorStats Supervisor::stats() const {
  SupervisorStats s = stats_;
  s.mean_command_duration_s = done_timed_ > 0 ? done_time_s_ / static_cast<double>(done_timed_) : 0.0;
  s.mean_commands_between_errors =
      static_cast<double>(s.commands_executed) / static_cast<double>(std::max<std::uint64_t>(1, s.errors_detected));
  return s;
}

}  // namespace teleprog::supervisor
