#pragma once
// The seed's completion-time formulas (§2.2 Eq. 1, §4.10 Eq. 3) evaluated from what a run
// measured, as the sweep's rows and plots use them:
//   N       the elementary motions executed (Move, Slide, Pivot, Grasp, Release, Insert), done or
//           failed: an injected guard-not-met fault runs its motion to the end and then fails it
//   t       the mean time of an executed elementary motion (done or failed)
//   n       motions per error: N / max(1, errors) (a run without errors counts its end as the one
//           intervention, as the report's mean_commands_between_errors does)
//   T_task  N x t, the task's time without delay
//   Eq. 1   (1 + 2 tau / t) x T_task = T_task + 2 tau N: move-and-wait's round trip per motion
//   Eq. 3   (1 + 2 tau / (n t)) x T_task = T_task + 2 tau x max(1, errors)

#include <cstdint>

namespace teleprog::sweep {

struct Theory {
  double t_s = 0;
  double n = 0;
  double T_task_s = 0;
  double eq1_s = 0;
  double eq3_s = 0;
};

/// From the one-way delay tau_s, the motions done and failed, their mean time t_s and the errors.
Theory theory_of(double tau_s, std::uint64_t done, std::uint64_t failed, double t_s, std::uint64_t errors);

}  // namespace teleprog::sweep
