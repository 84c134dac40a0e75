#include "common/transport/downlink_queue.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace teleprog::transport {

CommandStatus slim_status(CommandStatus s) {
  using State = CommandStatus::State;
  if (s.state == State::kFailed || s.state == State::kRejected) return s;
  s.wrench_E = {};
  s.reason.clear();
  s.achieved_pose = PoseValue{};
  if (s.state != State::kDone) s.termination.clear();
  return s;
}

DownlinkQueue::DownlinkQueue(DownlinkQueueConfig config) : config_(std::move(config)) {
  if (!config_.size) config_.size = &estimate_wire_size;
  if (!(config_.max_backlog_s >= 0)) {
    throw std::invalid_argument("DownlinkQueueConfig.max_backlog_s: must be >= 0, got " +
                                std::to_string(config_.max_backlog_s));
  }
  if (!(config_.state_share > 0 && config_.state_share <= 1)) {
    throw std::invalid_argument("DownlinkQueueConfig.state_share: must be in (0, 1], got " +
                                std::to_string(config_.state_share));
  }
}

int DownlinkQueue::lane_of(const Message& m) const {
  switch (topic_of(m)) {
    case Topic::kEnvironmentUpdate: return 1;
    case Topic::kWorkcellState: return 2;
    default: return 0;
  }
}

bool DownlinkQueue::merge(Message& message) {
  if (std::holds_alternative<WorkcellState>(message)) {
    if (lanes_[2].empty()) return false;
    lanes_[2].back() = std::move(message);  // telemetry: only the newest matters
    ++stats_.states_superseded;
    return true;
  }
  if (const auto* s = std::get_if<CommandStatus>(&message)) {
    for (auto& waiting : lanes_[0]) {
      const auto* w = std::get_if<CommandStatus>(&waiting);
      if (w != nullptr && w->seq == s->seq && w->stream_id == s->stream_id) {
        waiting = std::move(message);  // in its place: statuses keep their command order
        ++stats_.statuses_merged;
        return true;
      }
    }
    return false;
  }
  if (const auto* u = std::get_if<EnvironmentUpdate>(&message); u != nullptr && u->reason == "request") {
    for (auto& waiting : lanes_[1]) {
      const auto* w = std::get_if<EnvironmentUpdate>(&waiting);
      if (w != nullptr && w->reason == u->reason && w->related_seq == u->related_seq) {
        waiting = std::move(message);  // the newer answer is the current state
        ++stats_.updates_merged;
        return true;
      }
    }
  }
  return false;
}

void DownlinkQueue::push(Message message, double now_s) {
  if (direction_of(topic_of(message)) != Direction::kDownlink) return;
  ++stats_.pushed;
  if (const auto* s = std::get_if<CommandStatus>(&message)) ack_seq_ = std::max(ack_seq_, s->ack_seq);
  const int lane = lane_of(message);
  bool ahead = false;  // something of this priority or higher waits: it goes behind
  for (int l = 0; l <= lane; ++l) ahead = ahead || !lanes_[l].empty();
  if (!ahead && may_release(lane, now_s)) {
    release(std::move(message), lane, now_s);  // nothing waits: it leaves as it came
    return;
  }
  if (merge(message)) return;
  lanes_[lane].push_back(std::move(message));
}

void DownlinkQueue::release(Message m, int lane, double now_s) {
  if (auto* s = std::get_if<CommandStatus>(&m)) {
    s->ack_seq = std::max(s->ack_seq, ack_seq_);
    if (config_.slim_statuses) *s = slim_status(std::move(*s));
  }
  const double tx_s = config_.link.serialisation_s(config_.size(m));
  tx_free_s_ = std::max(now_s, tx_free_s_) + tx_s;
  if (lane == 2) next_state_s_ = now_s + tx_s / config_.state_share;
  ++stats_.released;
  out_.push_back(std::move(m));
}

double DownlinkQueue::backlog_free_s() const { return tx_free_s_ - config_.max_backlog_s; }

bool DownlinkQueue::may_release(int lane, double now_s) const {
  if (!(config_.link.bandwidth_bps > 0)) return true;
  if (now_s < backlog_free_s()) return false;
  return lane != 2 || now_s >= next_state_s_;
}

std::vector<Message> DownlinkQueue::take(double now_s) {
  for (;;) {
    int lane = 0;
    while (lane < 3 && lanes_[lane].empty()) ++lane;
    if (lane == 3 || !may_release(lane, now_s)) break;
    Message m = std::move(lanes_[lane].front());
    lanes_[lane].pop_front();
    release(std::move(m), lane, now_s);
  }
  return std::exchange(out_, {});
}

std::optional<double> DownlinkQueue::next_release_s() const {
  std::optional<double> next;
  for (int lane = 0; lane < 3; ++lane) {
    if (lanes_[lane].empty()) continue;
    double t = config_.link.bandwidth_bps > 0 ? backlog_free_s() : -1e300;
    if (lane == 2 && config_.link.bandwidth_bps > 0) t = std::max(t, next_state_s_);
    next = next ? std::min(*next, t) : t;
    if (lane < 2) break;  // a higher lane goes first anyway
  }
  return next;
}

std::size_t DownlinkQueue::waiting() const { return lanes_[0].size() + lanes_[1].size() + lanes_[2].size(); }

}  // namespace teleprog::transport
