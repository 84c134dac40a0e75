#include "link_emulator/link/in_memory_link.h"

#include <stdexcept>
#include <utility>

namespace teleprog::link {

InMemoryLink::InMemoryLink(const LinkProfile& profile, std::uint64_t run_seed,
                           const time::Clock& clock, SizeFunction size)
    : link_(profile, run_seed),
      clock_(clock),
      size_(std::move(size)),
      station_(*this, transport::Direction::kUplink),
      workcell_(*this, transport::Direction::kDownlink) {
  if (!size_) throw std::invalid_argument("InMemoryLink: empty size function");
}

bool InMemoryLink::Side::publish(const transport::Message& message) {
  return owner_.publish_from(outgoing_, message);
}

std::vector<transport::Message> InMemoryLink::Side::take() {
  owner_.update();
  return std::exchange(inbox, {});
}

bool InMemoryLink::publish_from(transport::Direction outgoing, const transport::Message& message) {
  const transport::Topic topic = transport::topic_of(message);
  if (transport::direction_of(topic) != outgoing) return false;
  const transport::FrameFormat format = link_frame_format(link_.profile(), outgoing);
  transport::LinkFrame frame;
  try {
    frame = transport::to_link_frame(message, format);
  } catch (const std::invalid_argument&) {
    return false;  // refused locally: a stream beyond the codec's bounds never enters the link
  }
  update();
  const double now_s = clock_.now_s();
  const std::size_t bytes = frame_bytes(frame, message, size_);
  const std::uint64_t id = next_id_++;

  std::size_t record_index = kNoRecord;
  if (keep_records_) {
    MessageRecord record;
    record.direction = transport::direction_name(outgoing);
    record.topic = transport::topic_name(topic);
    record.sequence = transport::header_of(message).seq;
    record.bytes = bytes;
    record.sent_s = now_s;
    records_.push_back(std::move(record));
    record_index = records_.size() - 1;
  }
  in_flight_.emplace(id, InFlight{std::move(frame), record_index});

  link_.channel(outgoing).submit(id, bytes, now_s);
  poll_channel(outgoing, now_s);  // zero-delay links and queue drops resolve at once
  return true;
}

void InMemoryLink::update() {
  const double now_s = clock_.now_s();
  poll_channel(transport::Direction::kUplink, now_s);
  poll_channel(transport::Direction::kDownlink, now_s);
}

void InMemoryLink::poll_channel(transport::Direction direction, double now_s) {
  Side& receiver = direction == transport::Direction::kUplink ? workcell_ : station_;
  for (const LinkChannel::Event& e : link_.channel(direction).poll(now_s)) {
    const auto it = in_flight_.find(e.id);
    if (it == in_flight_.end()) {
      throw std::logic_error("InMemoryLink: event for unknown message id " + std::to_string(e.id));
    }
    if (e.delivered) receiver.inbox.push_back(transport::from_link_frame(it->second.frame));
    if (!e.duplicate && it->second.record_index != kNoRecord) {
      MessageRecord& record = records_[it->second.record_index];
      if (e.delivered) {
        record.delivered_s = e.time_s;
      } else {
        record.drop_reason = drop_reason_name(e.reason);
      }
      completed_.push_back(it->second.record_index);
    }
    if (e.last_for_id) in_flight_.erase(it);
  }
}

std::vector<MessageRecord> InMemoryLink::take_completed_records() {
  std::vector<MessageRecord> out;
  out.reserve(completed_.size());
  for (const std::size_t i : completed_) out.push_back(records_[i]);
  completed_.clear();
  return out;
}

transport::LinkStatistics InMemoryLink::statistics(transport::Direction direction) const {
  if (direction == transport::Direction::kLocal) {
    throw std::invalid_argument("InMemoryLink::statistics: the local direction has no channel");
  }
  const LinkChannel& channel =
      direction == transport::Direction::kUplink ? link_.uplink() : link_.downlink();
  return to_link_statistics(channel.counters(), link_.profile().name, direction);
}

}  // namespace teleprog::link
