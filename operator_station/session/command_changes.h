#pragma once
// Which tracked commands changed since they were last reported (state or times): what a display of
// the commands in flight needs each cycle, without copying every command every cycle. Commands
// that are final and reported are not looked at again, and those the supervisor folded out of its
// history are forgotten here too.

#include "operator_station/supervisor/supervisor.h"

#include <cstdint>
#include <deque>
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
  std::deque<Seen> seen_;          // of the commands from first_seq_ on
  std::uint64_t first_seq_ = 0;
  std::uint64_t first_open_seq_ = 0;  // commands before this were final when last reported
};

}  // namespace teleprog::session
