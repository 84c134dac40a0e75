#pragma once
// The station driven by a written teleprogram (a command-language program, e.g. recorded from an
// earlier session with --commands-out) instead of a live operator: its streams are handed to the
// supervisor as an operator working ahead in the virtual world would produce them (each stream
// closes after the operator took the time to perform its motions), sent across the link, and
// tracked until the workcell confirms or fails them. A plain step object on injected time.

#include "common/lang/ast.h"
#include "operator_station/supervisor/supervisor.h"

#include <functional>
#include <optional>
#include <vector>

namespace teleprog::station {

struct ProgramSessionConfig {
  supervisor::SupervisorConfig supervisor;
  /// The operator's pace in the virtual world (issue: 0.05-0.1 m/s, 0.3 rad/s); a motion's
  /// operator time is its Time when given, else |p| / speed + |o| / rotation speed.
  double operator_speed_m_per_s = 0.05;
  double operator_speed_rad_per_s = 0.3;
  double grasp_time_s = 1.0;   ///< operator time of a Grasp, Release or Insert
};

struct ProgramSummary {
  double start_s = 0;            ///< first operator input
  double operator_time_s = 0;    ///< the operator's time to produce every stream
  double last_confirmation_s = -1;  ///< the remote's confirmation of the last command
  double task_time_s = -1;       ///< last confirmation - start (-1 while unfinished)
  bool success = false;
  std::string failure_reason;
  supervisor::SupervisorStats stats;
};

class ProgramSession {
 public:
  using StreamSink = std::function<void(std::uint64_t stream_id, std::uint64_t first_seq,
                                        const std::vector<lang::Command>&)>;
  /// @throws std::invalid_argument for an empty program or non-positive operator speeds.
  ProgramSession(const lang::Program& program, ProgramSessionConfig config);

  /// Called with every stream as it is submitted (for --commands-out).
  void on_stream(StreamSink sink) { sink_ = std::move(sink); }

  /// Messages to publish at now_s. The first call is the operator's first input.
  std::vector<transport::Message> step(double now_s);
  void on_message(const transport::Message& message, double now_s);

  /// Every stream submitted and confirmed, or stopped by a remote error.
  bool done() const;
  bool failed() const { return supervisor_.halted(); }
  std::optional<supervisor::RemoteError> take_error() { return supervisor_.take_error(); }
  ProgramSummary summary() const;
  const supervisor::Supervisor& supervisor() const { return supervisor_; }

  /// Operator time of one command (0 for the non-motion constructs).
  double operator_time_s(const lang::Command& command) const;

 private:
  ProgramSessionConfig config_;
  std::vector<lang::Stream> streams_;
  supervisor::Supervisor supervisor_;
  StreamSink sink_;
  std::size_t next_stream_ = 0;
  double start_s_ = -1;
  double next_ready_s_ = 0;  // when the operator has finished the next stream
  double operator_time_s_ = 0;
  std::optional<std::string> failure_;
};

}  // namespace teleprog::station
