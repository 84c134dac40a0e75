#include "operator_station/session/rollback_points.h"

#include <algorithm>
#include <iterator>

namespace teleprog::session {

void RollbackPoints::begin_cycle(const StepMark& mark, const Grip& grip) {
  marks_.emplace(mark.id, mark);
  grip_at_step_.emplace(mark.id, grip);
}

void RollbackPoints::sample(double t_s, int step_id) { sample_steps_.emplace_back(t_s, step_id); }

void RollbackPoints::stream_closed(std::uint64_t id, double t_end_s) {
  stream_step_[id] = step_at(t_end_s);
  // Streams close in time order: the samples before this one's end are not asked for again (the
  // last of them stays, it says the step at t_end_s), so a session of days keeps a few, not one
  // per cycle.
  const auto anchor = after(t_end_s);
  if (anchor - sample_steps_.begin() > 1) sample_steps_.erase(sample_steps_.begin(), anchor - 1);
}

std::vector<std::pair<double, int>>::const_iterator RollbackPoints::after(double t_s) const {
  // The samples' times are within a rounding of the cycle times: 1 ns decides.
  return std::upper_bound(sample_steps_.begin(), sample_steps_.end(), t_s + 1e-9,
                          [](double t, const std::pair<double, int>& s) { return t < s.first; });
}

int RollbackPoints::step_at(double t_s) const {
  const auto it = after(t_s);
  return it == sample_steps_.begin() ? 0 : std::prev(it)->second;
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
