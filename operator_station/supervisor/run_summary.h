#pragma once
// The outcome of a supervised run (seed §2.2, §4.10): when the operator began, how long she worked,
// when the remote confirmed the last command, and whether every command was done — the figures
// the delay experiments compare with Eq. 1 and Eq. 3.

#include "operator_station/supervisor/supervisor.h"

#include <cstdint>
#include <optional>
#include <string>

namespace teleprog::supervisor {

struct RunSummary {
  double start_s = 0;                 ///< the operator's first input [s, mission time]
  double operator_time_s = 0;         ///< the operator's time to produce every stream [s]
  double last_confirmation_s = -1;    ///< the remote's confirmation of the last command (-1: none)
  std::optional<double> task_time_s;  ///< last confirmation - start; empty unless success
  bool success = false;
  std::string failure_reason;         ///< "" on success; "unfinished" when nothing failed yet
  SupervisorStats stats;
};

/// What the supervisor's commands say about a run.
struct RunEnd {
  double start_s = 0;
  double operator_time_s = 0;
  /// The operator produced every stream (the program was sent, the live task is done).
  bool finished = false;
  /// Commands with seq below this were before the last recovery: they only need a final state
  /// (their errors were recovered). 0: every command must be done.
  std::uint64_t recovered_below_seq = 0;
  /// Set when the station failed on its own (the operator's task, the recoveries ran out).
  std::optional<std::string> failure;
};

/// The summary: success when `end.finished`, nothing failed on its own, the supervisor is not
/// halted and every command is done (or final, before the last recovery); the failure reason names
/// the first failed or rejected command otherwise.
RunSummary summarize(const Supervisor& supervisor, const RunEnd& end);

}  // namespace teleprog::supervisor
