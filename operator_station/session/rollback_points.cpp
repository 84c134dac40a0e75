#include "operator_station/session/rollback_points.h"

namespace teleprog::session {

void RollbackPoints::begin_cycle(const StepMark& mark, const Grip& grip) {
  marks_.emplace(mark.id, mark);
  grip_at_step_.emplace(mark.id, grip);
}

void RollbackPoints::sample(double t_s, int step_id) { sample_steps_.emplace_back(t_s, step_id); }

void RollbackPoints::stream_closed(std::uint64_t id, double t_end_s) { stream_step_[id] = step_at(t_end_s); }

int RollbackPoints::step_at(double t_s) const {
  // The samples' times are within a rounding of the cycle times: 1 ns decides.
  int step = 0;
  for (const auto& [t, s] : sample_steps_) {
    if (t > t_s + 1e-9) break;
    step = s;
  }
  return step;
}

int RollbackPoints::step_of_stream(std::uint64_t id, int otherwise) const {
  const auto it = stream_step_.find(id);
  return it != stream_step_.end() ? it->second : otherwise;
}

std::optional<Grip> RollbackPoints::grip_at(int step_id) const {
  const auto it = grip_at_step_.find(step_id);
  if (it == grip_at_step_.end()) return std::nullopt;
  return it->second;
}

const StepMark* RollbackPoints::mark(int step_id) const {
  const auto it = marks_.find(step_id);
  return it != marks_.end() ? &it->second : nullptr;
}

}  // namespace teleprog::session
