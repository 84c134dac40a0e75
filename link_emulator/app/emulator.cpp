#include "link_emulator/app/emulator.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace teleprog::link_emulator {

using transport::Direction;

Emulator::Emulator(const link::LinkProfile& profile, std::uint64_t seed, const time::Clock& clock,
                   SizeFunction size)
    : link_(profile, seed), clock_(clock), size_(std::move(size)), last_now_s_(clock.now_s()) {}

double Emulator::now_locked() {
  // The link model needs non-decreasing time across threads; the clock is monotonic, but two
  // threads may read it in one order and take the lock in the other.
  last_now_s_ = std::max(last_now_s_, clock_.now_s());
  return last_now_s_;
}

bool Emulator::offer(const transport::Message& message) {
  const transport::Topic topic = transport::topic_of(message);
  const Direction direction = transport::direction_of(topic);
  if (direction == Direction::kLocal) return false;
  transport::LinkFrame frame = transport::to_link_frame(message, link::link_frame_format(link_.profile(), direction));
  const std::size_t bytes = link::frame_bytes(frame, message, size_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now_s = now_locked();
    const std::uint64_t id = next_id_++;
    link::MessageRecord record;
    record.direction = transport::direction_name(direction);
    record.topic = transport::topic_name(topic);
    record.sequence = transport::header_of(message).seq;
    record.bytes = bytes;
    record.sent_s = now_s;
    records_.push_back(record);
    in_flight_.emplace(id, InFlight{std::move(frame), records_.size() - 1});
    link_.channel(direction).submit(id, bytes, now_s);
  }
  wake_.notify_one();
  return true;
}

void Emulator::run_once(const Deliver& deliver, double max_wait_s) {
  std::vector<std::pair<Direction, transport::LinkFrame>> due;
  std::unique_lock<std::mutex> lock(mutex_);
  const double now_s = now_locked();
  for (Direction direction : {Direction::kUplink, Direction::kDownlink}) {
    for (const auto& event : link_.channel(direction).poll(now_s)) {
      auto it = in_flight_.find(event.id);
      if (it == in_flight_.end()) continue;
      if (event.delivered) due.emplace_back(direction, it->second.frame);
      if (!event.duplicate) {
        auto& record = records_[it->second.record];
        if (event.delivered) {
          record.delivered_s = event.time_s;
        } else {
          record.drop_reason = link::drop_reason_name(event.reason);
        }
      }
      if (event.last_for_id) {
        completed_.push_back(it->second.record);
        in_flight_.erase(it);
      }
    }
  }
  if (!due.empty()) {
    lock.unlock();
    // Decoded on the far side, outside the lock.
    for (const auto& [direction, frame] : due) {
      deliver(direction, transport::from_link_frame(frame));
    }
    return;  // come straight back: more may have become due while publishing
  }
  double wait_s = max_wait_s;
  if (const auto next = link_.next_event_time()) wait_s = std::min(wait_s, *next - now_s);
  if (wait_s > 0) {
    wake_.wait_for(lock, std::chrono::duration<double>(wait_s));
  }
}

std::vector<link::MessageRecord> Emulator::take_completed_records() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<link::MessageRecord> out;
  out.reserve(completed_.size());
  std::sort(completed_.begin(), completed_.end());
  for (std::size_t index : completed_) out.push_back(records_[index]);
  completed_.clear();
  return out;
}

std::vector<link::MessageRecord> Emulator::shutdown() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::size_t> pending;
  for (const auto& [id, flight] : in_flight_) pending.push_back(flight.record);
  in_flight_.clear();
  std::sort(pending.begin(), pending.end());
  std::vector<link::MessageRecord> out;
  for (std::size_t index : pending) {
    records_[index].drop_reason = "in_flight_at_shutdown";
    out.push_back(records_[index]);
  }
  return out;
}

transport::LinkStatistics Emulator::statistics(Direction direction) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& channel = direction == Direction::kUplink ? link_.uplink() : link_.downlink();
  return link::to_link_statistics(channel.counters(), link_.profile().name, direction);
}

}  // namespace teleprog::link_emulator
