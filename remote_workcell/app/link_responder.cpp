#include "remote_workcell/app/link_responder.h"

#include <stdexcept>
#include <string>

namespace teleprog::workcell {

using transport::CommandStatus;

LinkResponder::LinkResponder(double state_period_s) : state_period_s_(state_period_s) {
  if (!(state_period_s > 0)) {
    throw std::invalid_argument("state period must be > 0 s, got " + std::to_string(state_period_s));
  }
}

CommandStatus LinkResponder::make_status(const transport::CommandReceiver::Delivered& d, double now_s,
                                         double echo_s) {
  CommandStatus status;
  status.header = {"workcell", status_seq_++, now_s};
  status.stream_id = d.stream_id;
  status.seq = d.command.seq;
  status.index_in_stream = d.index_in_stream;
  status.echo_sent_s = echo_s;
  if (d.command.op == "Ping") {
    status.state = CommandStatus::State::kDone;
    status.termination = "pong";
    ++pings_;
  } else {
    status.state = CommandStatus::State::kRejected;
    status.reason = "command '" + d.command.op + "' is not supported by this workcell";
  }
  return status;
}

std::vector<transport::Message> LinkResponder::on_message(const transport::Message& message,
                                                          double now_s) {
  std::vector<transport::Message> out;
  const auto* stream = std::get_if<transport::CommandStream>(&message);
  if (stream == nullptr) return out;
  const auto delivered = receiver_.on_message(*stream);
  for (const auto& d : delivered) {
    auto status = make_status(d, now_s, stream->header.sent_s);
    last_seq_ = d.command.seq;
    status.ack_seq = receiver_.ack_seq();
    out.emplace_back(status);
  }
  if (delivered.empty()) {
    // A duplicate or an early message: acknowledge what we have so the sender stops resending.
    CommandStatus ack;
    ack.header = {"workcell", status_seq_++, now_s};
    ack.stream_id = stream->stream_id;
    ack.seq = receiver_.ack_seq();
    ack.state = CommandStatus::State::kAccepted;
    ack.ack_seq = receiver_.ack_seq();
    ack.echo_sent_s = stream->header.sent_s;
    out.emplace_back(ack);
  }
  return out;
}

std::vector<transport::Message> LinkResponder::step(double now_s) {
  std::vector<transport::Message> out;
  if (next_state_s_ < 0 || now_s >= next_state_s_) {
    transport::WorkcellState state;
    state.header = {"workcell", state_seq_++, now_s};
    state.controller = transport::WorkcellState::Controller::kIdle;
    state.last_done_seq = last_seq_;
    state.ack_seq = receiver_.ack_seq();
    out.emplace_back(state);
    next_state_s_ = (next_state_s_ < 0 ? now_s : next_state_s_) + state_period_s_;
  }
  return out;
}

}  // namespace teleprog::workcell
