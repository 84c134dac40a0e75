#include "operator_station/ui/display.h"

namespace teleprog::ui {
namespace {

template <typename T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

void DisplayFrame::add(const session::SessionOutput& o) {
  // State: as after the tick (copy-assignments reuse the vectors' storage).
  session::SessionOutput& s = out;
  s.t_s = o.t_s;
  s.phase = o.phase;
  s.seen = o.seen;
  s.loop = o.loop;
  s.q_arm = o.q_arm;
  s.arm_following = o.arm_following;
  s.refusal = o.refusal;
  s.stats = o.stats;
  s.recoveries = o.recoveries;
  s.restart_step = o.restart_step;
  s.failure = o.failure;
  s.task_frame = o.task_frame;
  s.staged = o.staged;
  s.remote_state = o.remote_state;
  s.remote_state_received_s = o.remote_state_received_s;
  s.link = o.link;
  // Events: kept until the server sends them.
  append(s.streams, o.streams);
  append(s.alerts, o.alerts);
  append(s.command_changes, o.command_changes);
  append(s.sensed_moves, o.sensed_moves);
  if (o.remote_error) s.remote_error = o.remote_error;
}

void DisplayFrame::clear_events() {
  out.streams.clear();
  out.alerts.clear();
  out.command_changes.clear();
  out.sensed_moves.clear();
  out.remote_error.reset();
  model.reset();
  replies.clear();
}

}  // namespace teleprog::ui
