#include "common/transport/reliable.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::transport {

double LinkRate::serialisation_s(std::size_t payload_bytes) const {
  if (!(bandwidth_bps > 0)) return 0.0;
  return 8.0 * static_cast<double>(payload_bytes + framing_bytes) / bandwidth_bps;
}

std::uint64_t join_seq(std::uint64_t workcell_ack_seq) {
  const std::uint64_t epoch = workcell_ack_seq >> 32;
  if (epoch == 0xffffffffULL) {
    throw std::invalid_argument("join_seq: no command numbers left above ack seq " + std::to_string(workcell_ack_seq));
  }
  return (epoch + 1) << 32;
}

double initial_retransmit_timeout_s(double round_trip_s) {
  if (!(round_trip_s >= 0) || !std::isfinite(round_trip_s)) {
    throw std::invalid_argument("retransmit_timeout_for: round trip must be finite and >= 0, got " +
                                std::to_string(round_trip_s));
  }
  return 2.0 * round_trip_s + 2.0;
}

SenderConfig sender_config_for(double initial_rto_s, LinkRate link, const std::string& what) {
  if (!(initial_rto_s > 0) || !std::isfinite(initial_rto_s)) {
    throw std::invalid_argument(what + ": must be finite and > 0 s, got " + std::to_string(initial_rto_s));
  }
  SenderConfig c;
  c.rtt.initial_rto_s = initial_rto_s;
  c.rtt.max_rto_s = std::max(c.rtt.max_rto_s, initial_rto_s);
  c.link = link;
  return c;
}

namespace {

SenderConfig fixed_timeout(double retransmit_timeout_s) {
  SenderConfig c = sender_config_for(retransmit_timeout_s, {}, "CommandSender: retransmit timeout");
  c.rtt.min_rto_s = std::min(c.rtt.min_rto_s, retransmit_timeout_s);  // a fixed timeout: no floor above it
  return c;
}

}  // namespace

CommandSender::CommandSender(double retransmit_timeout_s) : CommandSender(fixed_timeout(retransmit_timeout_s)) {}

CommandSender::CommandSender(SenderConfig config) : config_(config), rtt_(config.rtt) {
  if (!(config_.max_backlog_s >= 0) || !(config_.link.bandwidth_bps >= 0)) {
    throw std::invalid_argument("SenderConfig: max_backlog_s and link.bandwidth_bps must be >= 0");
  }
}

std::size_t CommandSender::window_bytes() const {
  if (!(config_.link.bandwidth_bps > 0)) return 0;
  return static_cast<std::size_t>(std::ceil(config_.link.bandwidth_bps / 8.0 * rtt_.srtt_s()));
}

std::size_t CommandSender::bytes_in_pipe(double now_s) const {
  std::size_t bytes = 0;
  for (const auto& [last, p] : pending_) {
    if (!p.held_far && p.tx_end_s <= now_s) bytes += p.bytes;
  }
  return bytes;
}

bool CommandSender::admits(std::size_t bytes, double now_s) const {
  (void)bytes;  // a message of any size may start once the transmitter is (nearly) free
  if (!(config_.link.bandwidth_bps > 0)) return true;
  if (tx_free_s_ - now_s > config_.max_backlog_s) return false;
  const std::size_t in_pipe = bytes_in_pipe(now_s);
  return in_pipe == 0 || in_pipe <= window_bytes();
}

double CommandSender::record_copy(std::size_t bytes, double now_s) {
  const double start_s = std::max(now_s, tx_free_s_);
  tx_free_s_ = start_s + config_.link.serialisation_s(bytes);
  return tx_free_s_;
}

void CommandSender::on_other_sent(std::size_t bytes, double now_s) { record_copy(bytes, now_s); }

void CommandSender::on_sent(const CommandStream& message, std::size_t bytes, double now_s) {
  if (message.commands.empty()) {
    record_copy(bytes, now_s);
    return;  // nothing to deliver reliably
  }
  std::uint64_t expected = next_seq_;
  for (const auto& command : message.commands) {
    if (command.seq != expected) {
      throw std::invalid_argument("CommandSender: command seq " + std::to_string(command.seq) +
                                  " where " + std::to_string(expected) + " was expected");
    }
    ++expected;
  }
  next_seq_ = expected;
  Pending p;
  p.message = message;
  p.bytes = bytes;
  p.tx_end_s = record_copy(bytes, now_s);
  p.deadline_s = p.tx_end_s + rto_s();
  p.copies = 1;
  pending_[expected - 1] = std::move(p);
}

void CommandSender::feedback(const Pending& covered, double now_s) {
  // Karn: a message sent more than once gives no sample (which copy was answered is unknown).
  if (covered.copies == 1) rtt_.sample(now_s - covered.tx_end_s);
  // The far side answers: the link is up, the back-off has done its job.
  last_feedback_s_ = now_s;
  backoffs_ = 0;
}

void CommandSender::on_ack(std::uint64_t ack_seq, double now_s) {
  if (ack_seq <= acked_seq_) return;
  acked_seq_ = ack_seq;
  const auto end = pending_.upper_bound(ack_seq);
  if (end != pending_.begin()) {
    // One sample per acknowledgement: the newest message it covers that was not already held.
    const Pending* newest = nullptr;
    for (auto it = pending_.begin(); it != end; ++it) {
      if (!it->second.held_far) newest = &it->second;
    }
    if (newest != nullptr) feedback(*newest, now_s);
  }
  pending_.erase(pending_.begin(), end);
}

void CommandSender::on_received(std::uint64_t last_seq, double now_s) {
  const auto it = pending_.find(last_seq);
  if (it == pending_.end() || it->second.held_far) return;
  it->second.held_far = true;
  feedback(it->second, now_s);
}

CommandSender::Pending* CommandSender::oldest_outstanding() {
  for (auto& [last, p] : pending_) {
    if (!p.held_far) return &p;
  }
  return nullptr;
}

std::optional<CommandStream> CommandSender::take_retransmission(double now_s) {
  const Pending* oldest = oldest_outstanding();
  Pending* due = nullptr;
  bool probe = false;
  for (auto& [last, p] : pending_) {
    if (p.held_far || now_s < p.deadline_s) continue;
    if (last_feedback_s_ > p.tx_end_s) {
      due = &p;  // the far side answered since it left: this copy was lost
      break;
    }
    if (&p == oldest) {
      due = &p;  // no answer since it left: perhaps an outage; only the oldest probes the link
      probe = true;
      break;
    }
  }
  if (due == nullptr || !admits(due->bytes, now_s)) return std::nullopt;
  if (probe) ++backoffs_;
  due->tx_end_s = record_copy(due->bytes, now_s);
  due->deadline_s = due->tx_end_s + rto_s();
  ++due->copies;
  ++retransmissions_;
  CommandStream copy = due->message;
  copy.retransmission = true;
  return copy;
}

std::vector<CommandStream> CommandSender::due_for_retransmission(double now_s) {
  std::vector<CommandStream> out;
  while (auto m = take_retransmission(now_s)) out.push_back(std::move(*m));
  return out;
}

std::optional<double> CommandSender::next_deadline_s() const {
  std::optional<double> next;
  for (const auto& [last_seq, pending] : pending_) {
    if (pending.held_far) continue;  // acknowledged selectively: never resent
    if (!next || pending.deadline_s < *next) next = pending.deadline_s;
  }
  return next;
}

void CommandSender::clear_pending() {
  pending_.clear();
  backoffs_ = 0;
}

void CommandSender::resync(std::uint64_t next_seq) {
  if (next_seq < next_seq_) {
    throw std::invalid_argument("CommandSender::resync(" + std::to_string(next_seq) +
                                ") would reuse sequence numbers (next is " +
                                std::to_string(next_seq_) + ")");
  }
  clear_pending();
  next_seq_ = next_seq;
  acked_seq_ = next_seq - 1;
}

void CommandSender::forget_selective_acks() {
  for (auto& [last, p] : pending_) p.held_far = false;
}

std::vector<CommandReceiver::Delivered> CommandReceiver::on_message(const CommandStream& message) {
  bool fresh = false;
  for (const auto& command : message.commands) {
    const std::uint32_t index_in_stream =
        static_cast<std::uint32_t>(command.seq - message.first_seq);
    if (command.seq < next_expected_ || early_.count(command.seq) != 0) {
      ++duplicates_;
      continue;
    }
    fresh = true;
    early_.emplace(command.seq, Delivered{message.stream_id, index_in_stream, command});
  }
  last_was_duplicate_ = !fresh;
  return take_ready();
}

std::vector<CommandReceiver::Delivered> CommandReceiver::take_ready() {
  std::vector<Delivered> ready;
  if (held_) return ready;
  for (auto it = early_.begin(); it != early_.end() && it->first == next_expected_;) {
    ready.push_back(std::move(it->second));
    it = early_.erase(it);
    ++next_expected_;
  }
  return ready;
}

std::vector<CommandReceiver::Delivered> CommandReceiver::resync(std::uint64_t next_seq) {
  std::vector<Delivered> dropped;
  const auto end = early_.lower_bound(next_seq);
  for (auto it = early_.begin(); it != end; ++it) dropped.push_back(std::move(it->second));
  early_.erase(early_.begin(), end);
  next_expected_ = next_seq;
  return dropped;
}

}  // namespace teleprog::transport
