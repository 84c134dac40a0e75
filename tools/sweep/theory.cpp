#include "tools/sweep/theory.h"

#include <algorithm>

namespace teleprog::sweep {

Theory theory_of(double tau_s, std::uint64_t done, std::uint64_t failed, double t_s, std::uint64_t errors) {
  Theory th;
  th.t_s = t_s;
  const double N = static_cast<double>(done + failed);
  th.n = N / static_cast<double>(std::max<std::uint64_t>(1, errors));
  th.T_task_s = N * t_s;
  if (t_s > 0) {
    th.eq1_s = (1 + 2 * tau_s / t_s) * th.T_task_s;
    th.eq3_s = th.n > 0 ? (1 + 2 * tau_s / (th.n * t_s)) * th.T_task_s : 0.0;
  }
  return th;
}

}  // namespace teleprog::sweep
