// The person at the station: the operator's decisions after a remote error, the on-line task
// dialogue, and the display's part of the session's output (station_session.h).
#include "common/log/log.h"
#include "operator_station/session/station_session.h"

#include <stdexcept>

namespace teleprog::session {

const SessionOutput& StationSession::operator_resume(double now_s) {
  if (phase_ != Phase::kAwaitingOperator) {
    throw std::logic_error(std::string("operator_resume: nothing to resume (the session is ") + to_string(phase_) + ")");
  }
  begin_call();
  log::info("the operator resumes after the remote error at seq {}", error_ ? error_->seq : 0);
  resume_after_recovery(now_s, out_.restart_step.value_or(0));
  refresh();
  return out_;
}

const SessionOutput& StationSession::operator_abort(double now_s) {
  if (phase_ == Phase::kFailed || done()) {
    throw std::logic_error(std::string("operator_abort: the session is ") + to_string(phase_) + " already");
  }
  begin_call();
  std::string why = "aborted by the operator";
  if (error_) why += " after the remote error at seq " + std::to_string(error_->seq) + " (" + error_->op + "): " + error_->reason;
  log::info("{}", why);
  failure_ = why;
  phase_ = Phase::kFailed;
  out_.uplink.emplace_back(supervisor_.abort(now_s));
  refresh();
  return out_;
}

const SessionOutput& StationSession::edit_task(const TaskEdit& edit) {
  begin_call();
  site_.edit_task(edit);
  site_changed_ = true;
  refresh();
  return out_;
}

void StationSession::note_display_message(const transport::Message& message, double now_s) {
  if (const auto* state = std::get_if<transport::WorkcellState>(&message)) {
    out_.remote_state = *state;
    out_.remote_state_received_s = now_s;
  } else if (const auto* stats = std::get_if<transport::LinkStatistics>(&message)) {
    out_.link[stats->direction == "uplink" ? 0 : 1] = *stats;
  }
}

void StationSession::refresh_display() {
  const cmdgen::CommandGenerator::CurrentFrame f = gen_.current_frame();
  out_.task_frame.name = f.name;
  out_.task_frame.X_WT = model_.robot.X_WB * f.X_BT;
  out_.staged.clear();
  for (const auto& [name, X_WO] : site_.staged()) out_.staged.push_back({name, X_WO});
  // The model's objects move by a release (the held one), the end of a push (the pushed one) or
  // a sensed pose: whatever else moved since the last refresh was sensed.
  const auto& objects = site_.model().objects;
  if (model_poses_.size() == objects.size()) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const auto& o = objects[i];
      if (o.name == last_held_ || o.name == last_pushed_ || o.X_WO.matrix() == model_poses_[i].matrix()) continue;
      out_.sensed_moves.push_back({o.name, model_poses_[i], o.X_WO});
    }
  }
  model_poses_.resize(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) model_poses_[i] = objects[i].X_WO;
  last_held_ = site_.grip().object;
  last_pushed_ = site_.pushed();
}

}  // namespace teleprog::session
