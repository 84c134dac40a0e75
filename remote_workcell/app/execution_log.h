#pragma once
// The workcell's own record of what it was given and what it did, on disk, written before what
// it reports leaves (an acknowledgement, a start, a result): a workcell restarted mid-task reads
// it back (replay_execution_log) and neither forgets an acknowledged command nor executes one
// twice; tests and the soak count executions on it, not on the station's counters.
//
// One event per line, appended and flushed:
//   R <seq> <stream> <index>   delivered in order and accepted (acknowledged)
//   J <seq>                    rejected (never executed)
//   S <seq>                    started executing (a motion, or an Insert)
//   D <seq>                    done (executed)
//   F <seq>                    failed (it may have moved the robot)
//   X <seq>                    discarded (never executed)
//   A <seq>                    resynchronised: <seq> is the next command expected (a resume)
//   P <q1..q6> <opening> [<object> <x y z qw qx qy qz>]*   the physical state after a result
//   B                          the workcell (re)started on this log
// A command was executed when it has an S or a D line; exactly once means at most one of each.
//
//   workcell::ExecutionLog log("run/exec.log");     // appends; "" keeps nothing
//   log.append(ExecutionLog::Event::kDone, 12);
//   const auto replay = workcell::replay_execution_log("run/exec.log");

#include "common/geometry/pose.h"
#include "common/robot/robot_model.h"

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::workcell {

class ExecutionLog {
 public:
  enum class Event : char {
    kReceived = 'R', kRejected = 'J', kStarted = 'S', kDone = 'D', kFailed = 'F', kDiscarded = 'X', kResync = 'A',
    kBoot = 'B'
  };
  /// Appends to `path` (created when absent); an empty path records nothing.
  /// @throws std::runtime_error naming the file when it cannot be opened.
  explicit ExecutionLog(const std::string& path = "");
  ~ExecutionLog();
  ExecutionLog(const ExecutionLog&) = delete;
  ExecutionLog& operator=(const ExecutionLog&) = delete;

  bool enabled() const { return file_ != nullptr; }
  void append(Event event, std::uint64_t seq, std::uint64_t stream_id = 0, std::uint32_t index = 0);
  /// The physical state after a result: joints [rad], gripper opening [m], movable objects' poses.
  void physical(const robot::Joints& q, double opening_m, const std::map<std::string, geometry::Pose>& objects);
  const std::string& path() const { return path_; }

 private:
  void write(const std::string& line);
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// What a log says.
struct ExecutionReplay {
  struct Command {
    std::uint64_t stream_id = 0;
    std::uint32_t index = 0;
    bool started = false;
    char final_event = 0;  ///< 'D', 'F', 'X', 'J' or 0 (still open)
  };
  std::map<std::uint64_t, Command> commands;  ///< every delivered command by seq
  std::uint64_t delivered_through = 0;        ///< the receiver's ack: highest delivered or resynchronised past
  std::optional<robot::Joints> q;             ///< the last physical state
  double opening_m = 0;
  std::map<std::string, geometry::Pose> objects;
  int boots = 0;
  /// seq -> executions (S or D lines; a command done without a start counts once).
  std::map<std::uint64_t, int> executions;
  /// Delivered commands without a result, in seq order: acknowledged, not finished.
  std::vector<std::uint64_t> open() const;
};

/// Reads a log (a missing file is an empty log). @throws std::runtime_error "FILE:LINE: ..." for
/// a malformed line.
ExecutionReplay replay_execution_log(const std::string& path);

}  // namespace teleprog::workcell
