# Seed Figure 3 analogue (§4.10, Eq. 3): teleprogramming at tau = 10 s with t = 1 s motions and
# n = 1, 10 and 100 motions per error (the workcell's injected guard-not-met errors, p = 1 / n),
# beside move-and-wait on the same tasks (the seed: "n = 1 corresponds to the move-and-wait
# strategy").
# Run: teleprog sweep --config configs/experiments/fig3.yaml --out out/fig3 && teleprog sweep plot out/fig3
name: fig3
description: Figure 3 analogue - teleprogramming at tau = 10 s, t = 1 s, n in {1, 10, 100}
max_time_s: 20000
max_recoveries: 100000
plots: [fig3]
grids:
  - scenarios:
      - generated: {motions: [30, 60, 120, 240], motion_s: 1.0}
    policies: [teleprogramming]
    links:
      - {profile: configs/links/seed_tau10.yaml}
    faults: {n: [1, 10, 100], kinds: [guard_not_met]}
  - scenarios:
      - generated: {motions: [30, 60, 120, 240], motion_s: 1.0}
    policies: [move-and-wait]
    links:
      - {profile: configs/links/seed_tau10.yaml}
