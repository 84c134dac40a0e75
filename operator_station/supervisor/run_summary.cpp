#include "operator_station/supervisor/run_summary.h"

#include <algorithm>

namespace teleprog::supervisor {

RunSummary summarize(const Supervisor& supervisor, const RunEnd& end) {
  RunSummary s;
  s.start_s = end.start_s;
  s.operator_time_s = end.operator_time_s;
  s.stats = supervisor.stats();
  const auto& commands = supervisor.commands();
  // Folded commands were done, or dropped before a resume (Supervisor::fold_history).
  const FoldedHistory& folded = supervisor.folded();
  bool all_done = end.finished && !end.failure && !supervisor.halted() && (!commands.empty() || folded.commands > 0);
  double last = folded.last_finished_s;
  for (const auto& c : commands) {
    if (c.seq < end.recovered_below_seq) {
      all_done = all_done && is_final(c.state);
    } else {
      all_done = all_done && c.state == CommandState::kDone;
      if (s.failure_reason.empty() && (c.state == CommandState::kFailed || c.state == CommandState::kRejected)) {
        s.failure_reason = "seq " + std::to_string(c.seq) + " " + lang::op_name(c.command.op) + " " +
                           state_name(c.state) + ": " + c.reason;
      }
    }
    if (is_final(c.state)) last = std::max(last, c.finished_s);
  }
  if (end.failure) s.failure_reason = *end.failure;
  s.success = all_done;
  s.last_confirmation_s = last;
  if (all_done && last >= 0) s.task_time_s = last - end.start_s;
  if (!all_done && s.failure_reason.empty()) s.failure_reason = "unfinished";
  return s;
}

}  // namespace teleprog::supervisor
