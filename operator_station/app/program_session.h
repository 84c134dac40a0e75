#pragma once
// The station driven by a written teleprogram (a command-language program, e.g. recorded from an
// earlier session with --commands-out) instead of a live operator: its streams are handed to the
// supervisor as an operator working ahead in the virtual world would produce them (each stream
// closes after the operator took the time to perform its motions), sent across the link, and
// tracked until the workcell confirms or fails them. A plain step object on injected time, with
// the live session's transport shape (receive, poll).

#include "common/lang/ast.h"
#include "operator_station/supervisor/run_summary.h"
#include "operator_station/supervisor/supervisor.h"

#include <optional>
#include <string>
#include <vector>

namespace teleprog::station {

struct ProgramSessionConfig {
  supervisor::SupervisorConfig supervisor;
  /// The operator's pace in the virtual world (0.05-0.1 m/s, 0.3 rad/s); a motion's operator time
  /// is its Time when given, else |p| / speed + |o| / rotation speed.
  double operator_speed_m_per_s = 0.05;
  double operator_speed_rad_per_s = 0.3;
  double grasp_time_s = 1.0;   ///< operator time of a Grasp, Release or Insert
};

/// A stream as the station sent it (for --commands-out).
struct SentStream {
  std::uint64_t id = 0;         ///< stream id (0: not taken, the supervisor was halted)
  std::uint64_t first_seq = 0;  ///< seq of its first command
  std::vector<lang::Command> commands;
};

class ProgramSession {
 public:
  /// @throws std::invalid_argument for an empty program or non-positive operator speeds.
  ProgramSession(const lang::Program& program, ProgramSessionConfig config);

  /// A downlink message (statuses and states go to the supervisor).
  void receive(const transport::Message& message, double now_s);
  /// Messages to publish at now_s. The first call is the operator's first input.
  std::vector<transport::Message> poll(double now_s);
  /// The streams submitted since the last call.
  std::vector<SentStream> take_streams();

  /// Every stream submitted and confirmed, or stopped by a remote error; or refused at once: the
  /// workcell acknowledged a seq this program never gave: another station's mission (a written
  /// program does not join one).
  bool done() const;
  /// The earliest time >= now_s at which poll() may send something without a new message (the
  /// operator closes the next stream, the supervisor sends or retransmits); nullopt: nothing
  /// until a message arrives.
  std::optional<double> next_event_s(double now_s) const;
  std::optional<supervisor::RemoteError> take_error() { return supervisor_.take_error(); }
  supervisor::RunSummary summary() const;
  const std::vector<supervisor::TrackedCommand>& commands() const { return supervisor_.commands(); }
  const supervisor::FoldedHistory& folded() const { return supervisor_.folded(); }

  /// Operator time of one command (0 for the non-motion constructs).
  double operator_time_s(const lang::Command& command) const;

 private:
  double stream_time_s(std::size_t index) const;

  ProgramSessionConfig config_;
  std::vector<lang::Stream> streams_;
  supervisor::Supervisor supervisor_;
  std::vector<SentStream> sent_;
  std::size_t next_stream_ = 0;
  double start_s_ = -1;
  double next_ready_s_ = 0;  // when the operator has finished the next stream
  double operator_time_s_ = 0;
  std::optional<std::string> refusal_;  // the workcell was mid-mission: nothing is sent
};

}  // namespace teleprog::station
