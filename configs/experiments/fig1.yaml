# Seed Figure 1 analogue (§2.2, Eq. 1): move-and-wait over a pure delay tau, total time against
# task time for t = 1 s elementary motions (generated tasks, tools/sweep/generated_task.h).
# Run: teleprog sweep --config configs/experiments/fig1.yaml --out out/fig1 && teleprog sweep plot out/fig1
name: fig1
description: Figure 1 analogue - move-and-wait, total vs task time, t = 1 s, tau in {0, 1, 2, 5, 10} s
max_time_s: 20000
plots: [fig1]
grids:
  - scenarios:
      - generated: {motions: [30, 60, 120, 240], motion_s: 1.0}
    policies: [move-and-wait]
    links:
      - {profile: configs/links/seed_tau10.yaml, tau_s: [0, 1, 2, 5, 10]}
