#include "operator_station/session/command_changes.h"

namespace teleprog::session {

void CommandChanges::collect(const std::vector<supervisor::TrackedCommand>& commands,
                             std::vector<supervisor::TrackedCommand>& out) {
  if (commands.empty()) return;
  // The supervisor folds final commands out of the front of its history: so does this.
  const std::uint64_t front = commands.front().seq;
  if (seen_.empty()) first_seq_ = front;
  while (first_seq_ < front && !seen_.empty()) {
    seen_.pop_front();
    ++first_seq_;
  }
  if (seen_.empty()) first_seq_ = front;
  // A new command has never been reported: times of -2 differ from any a command can have.
  const std::size_t offset = static_cast<std::size_t>(front - first_seq_);
  seen_.resize(offset + commands.size(), Seen{supervisor::CommandState::kQueued, -2, -2, -2});
  bool all_final_so_far = true;
  const std::size_t start = first_open_seq_ > front ? static_cast<std::size_t>(first_open_seq_ - front) : 0;
  for (std::size_t i = start; i < commands.size(); ++i) {
    const auto& c = commands[i];
    Seen& seen = seen_[offset + i];
    if (seen.state != c.state || seen.sent_s != c.sent_s || seen.started_s != c.started_s ||
        seen.finished_s != c.finished_s) {
      seen = Seen{c.state, c.sent_s, c.started_s, c.finished_s};
      out.push_back(c);
    }
    all_final_so_far = all_final_so_far && supervisor::is_final(c.state);
    if (all_final_so_far) first_open_seq_ = c.seq + 1;
  }
}

}  // namespace teleprog::session
