#include "operator_station/app/link_check.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace teleprog::station {

namespace {

transport::SenderConfig sender_config(const LinkCheckConfig& c) {
  return transport::sender_config_for(c.retransmit_timeout_s, c.uplink, "LinkCheckConfig.retransmit_timeout_s");
}

}  // namespace

LinkCheck::LinkCheck(LinkCheckConfig config)
    : config_(config), sender_(sender_config(config)) {
  if (config.pings < 1) throw std::invalid_argument("pings must be >= 1, got " + std::to_string(config.pings));
  if (!(config.period_s > 0)) {
    throw std::invalid_argument("ping period must be > 0 s, got " + std::to_string(config.period_s));
  }
}

std::vector<transport::Message> LinkCheck::step(double now_s) {
  std::vector<transport::Message> out;
  if (sent_ < config_.pings && (next_ping_s_ < 0 || now_s >= next_ping_s_)) {
    transport::CommandStream stream;
    stream.header = {"station", next_message_seq_++, now_s};
    stream.stream_id = static_cast<std::uint64_t>(sent_) + 1;
    stream.first_seq = sender_.next_seq();
    transport::WireCommand ping;
    ping.seq = stream.first_seq;
    ping.op = "Ping";
    transport::CommandArg index;
    index.kind = transport::CommandArg::Kind::kScalar;
    index.scalars.push_back({static_cast<double>(sent_ + 1), ""});
    ping.args.push_back(index);
    stream.commands.push_back(ping);
    sender_.on_sent(stream, transport::estimate_wire_size(stream), now_s);
    out.emplace_back(stream);
    ++sent_;
    next_ping_s_ = (next_ping_s_ < 0 ? now_s : next_ping_s_) + config_.period_s;
  }
  for (auto& resend : sender_.due_for_retransmission(now_s)) {
    resend.header = {"station", next_message_seq_++, now_s};
    out.emplace_back(std::move(resend));
  }
  return out;
}

void LinkCheck::on_message(const transport::Message& message, double now_s) {
  if (const auto* status = std::get_if<transport::CommandStatus>(&message)) {
    sender_.on_ack(status->ack_seq, now_s);
    if (status->state == transport::CommandStatus::State::kDone && status->termination == "pong" &&
        !answered_[status->seq]) {
      answered_[status->seq] = true;
      round_trips_s_.push_back(now_s - status->echo_sent_s);
    }
  } else if (std::holds_alternative<transport::WorkcellState>(message)) {
    ++states_received_;
  }
}

double median(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("median of an empty list");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace teleprog::station
