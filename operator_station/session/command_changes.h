#pragma once
// Which tracked commands changed since they were last reported (state or times): what a display of
// the commands in flight needs each cycle, without copying every command every cycle. Commands
// that are final and reported are not looked at again.

#include "operator_station/supervisor/supervisor.h"

#include <vector>

namespace teleprog::session {

class CommandChanges {
 public:
  /// Appends to `out` every command of `commands` (the supervisor's, in seq order) whose state or
  /// times differ from when it was last reported, and remembers them as reported.
  void collect(const std::vector<supervisor::TrackedCommand>& commands, std::vector<supervisor::TrackedCommand>& out);

 private:
  struct Seen {
    supervisor::CommandState state;
    double sent_s, started_s, finished_s;
  };
  std::vector<Seen> seen_;
  std::size_t first_open_ = 0;  // commands before this were final when last reported
};

}  // namespace teleprog::session
