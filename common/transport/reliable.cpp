#include "common/transport/reliable.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::transport {

CommandSender::CommandSender(double retransmit_timeout_s) : timeout_s_(retransmit_timeout_s) {
  if (!(retransmit_timeout_s > 0) || !std::isfinite(retransmit_timeout_s)) {
    throw std::invalid_argument("CommandSender: retransmit timeout must be > 0 s, got " +
                                std::to_string(retransmit_timeout_s));
  }
}

void CommandSender::on_sent(const CommandStream& message, double now_s) {
  if (message.commands.empty()) return;  // nothing to deliver reliably
  std::uint64_t expected = next_seq_;
  for (const auto& command : message.commands) {
    if (command.seq != expected) {
      throw std::invalid_argument("CommandSender: command seq " + std::to_string(command.seq) +
                                  " where " + std::to_string(expected) + " was expected");
    }
    ++expected;
  }
  next_seq_ = expected;
  pending_[expected - 1] = Pending{message, now_s + timeout_s_};
}

void CommandSender::on_ack(std::uint64_t ack_seq) {
  if (ack_seq <= acked_seq_) return;
  acked_seq_ = ack_seq;
  pending_.erase(pending_.begin(), pending_.upper_bound(ack_seq));
}

std::vector<CommandStream> CommandSender::due_for_retransmission(double now_s) {
  std::vector<CommandStream> due;
  for (auto& [last_seq, pending] : pending_) {
    if (now_s >= pending.deadline_s) {
      pending.deadline_s = now_s + timeout_s_;
      pending.message.retransmission = true;
      due.push_back(pending.message);
      ++retransmissions_;
    }
  }
  return due;
}

std::optional<double> CommandSender::next_deadline_s() const {
  std::optional<double> next;
  for (const auto& [last_seq, pending] : pending_) {
    if (!next || pending.deadline_s < *next) next = pending.deadline_s;
  }
  return next;
}

void CommandSender::clear_pending() { pending_.clear(); }

void CommandSender::resync(std::uint64_t next_seq) {
  if (next_seq < next_seq_) {
    throw std::invalid_argument("CommandSender::resync(" + std::to_string(next_seq) +
                                ") would reuse sequence numbers (next is " +
                                std::to_string(next_seq_) + ")");
  }
  pending_.clear();
  next_seq_ = next_seq;
  acked_seq_ = next_seq - 1;
}

std::vector<CommandReceiver::Delivered> CommandReceiver::on_message(const CommandStream& message) {
  std::vector<Delivered> ready;
  for (const auto& command : message.commands) {
    const std::uint32_t index_in_stream =
        static_cast<std::uint32_t>(command.seq - message.first_seq);
    if (command.seq < next_expected_ || early_.count(command.seq) != 0) {
      ++duplicates_;
      continue;
    }
    early_.emplace(command.seq, Delivered{message.stream_id, index_in_stream, command});
  }
  for (auto it = early_.begin(); it != early_.end() && it->first == next_expected_;) {
    ready.push_back(std::move(it->second));
    it = early_.erase(it);
    ++next_expected_;
  }
  return ready;
}

void CommandReceiver::resync(std::uint64_t next_seq) {
  next_expected_ = next_seq;
  early_.erase(early_.begin(), early_.lower_bound(next_seq));
}

}  // namespace teleprog::transport
