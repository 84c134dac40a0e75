#include "tools/run/idle_jump.h"

#include <algorithm>

namespace teleprog::run {

double idle_until_s(std::optional<double> link_next_s, std::optional<double> station_next_s, double state_due_s,
                    double dt_s, double max_time_s) {
  double until = std::min(max_time_s, state_due_s - dt_s);
  if (link_next_s) until = std::min(until, *link_next_s);
  if (station_next_s) until = std::min(until, *station_next_s);
  return until;
}

std::int64_t idle_ticks(std::int64_t step, double dt_s, double until_s) {
  std::int64_t ticks = 0;
  while (static_cast<double>(step + ticks) * dt_s < until_s) ++ticks;
  return ticks;
}

}  // namespace teleprog::run
