#pragma once
// Where a rollback after a remote error goes (seed §4.9): the step marks the operator gave, what
// the hand held when each step began, and the step each stream ended in. The failed stream's
// step is where the operator restarts; the grip at its start is what the remote still holds.

#include "operator_station/session/session_io.h"
#include "operator_station/session/virtual_site.h"

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace teleprog::session {

class RollbackPoints {
 public:
  /// A cycle of step `mark` begins with the hand holding `grip` (the first cycle of each step
  /// keeps its grip and mark).
  void begin_cycle(const StepMark& mark, const Grip& grip);
  /// The cycle's sample at t_s belongs to step `step_id`.
  void sample(double t_s, int step_id);
  /// Stream `id` (submitted) ended with its sample at t_end_s.
  void stream_closed(std::uint64_t id, double t_end_s);

  /// The step stream `id` ended in; `otherwise` when the stream is unknown.
  int step_of_stream(std::uint64_t id, int otherwise) const;
  /// What the hand held when `step_id` began (nullopt: never marked).
  std::optional<Grip> grip_at(int step_id) const;
  /// The step's mark as first given (nullptr: never marked).
  const StepMark* mark(int step_id) const;
  /// Samples kept (those a later stream's end may still fall among).
  std::size_t samples_kept() const { return sample_steps_.size(); }

 private:
  int step_at(double t_s) const;
  /// The first sample later than t_s.
  std::vector<std::pair<double, int>>::const_iterator after(double t_s) const;

  std::map<int, StepMark> marks_;
  std::map<int, Grip> grip_at_step_;
  std::vector<std::pair<double, int>> sample_steps_;  // (t_s, step id) per sample, in time order
  std::map<std::uint64_t, int> stream_step_;          // stream id -> step at its end
};

}  // namespace teleprog::session
