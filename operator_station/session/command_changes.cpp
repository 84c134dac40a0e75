#include "operator_station/session/command_changes.h"

namespace teleprog::session {

void CommandChanges::collect(const std::vector<supervisor::TrackedCommand>& commands,
                             std::vector<supervisor::TrackedCommand>& out) {
  // A new command has never been reported: times of -2 differ from any a command can have.
  seen_.resize(commands.size(), Seen{supervisor::CommandState::kQueued, -2, -2, -2});
  bool all_final_so_far = true;
  for (std::size_t i = first_open_; i < commands.size(); ++i) {
    const auto& c = commands[i];
    Seen& seen = seen_[i];
    if (seen.state != c.state || seen.sent_s != c.sent_s || seen.started_s != c.started_s ||
        seen.finished_s != c.finished_s) {
      seen = Seen{c.state, c.sent_s, c.started_s, c.finished_s};
      out.push_back(c);
    }
    all_final_so_far = all_final_so_far && supervisor::is_final(c.state);
    if (all_final_so_far) first_open_ = i + 1;
  }
}

}  // namespace teleprog::session
