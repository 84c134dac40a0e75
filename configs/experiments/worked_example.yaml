# The seed's worked example (§2.2 and §4.10): a 20-minute task of 1 s elementary motions at
# tau = 10 s takes about 7 h by move-and-wait (Eq. 1) and about 24 min by teleprogramming with
# n = 100 (Eq. 3). The generated task has 1200 motions; the workcell injects a guard-not-met
# error into each motion with p = 1/100. Idle time is jumped: both runs take minutes.
# Run: teleprog sweep --config configs/experiments/worked_example.yaml --out out/worked_example
name: worked_example
description: The seed's worked example - 20 min of 1 s motions at tau = 10 s, move-and-wait vs teleprogramming (n = 100)
max_time_s: 40000
max_recoveries: 100000
plots: [worked]
grids:
  - scenarios:
      - generated: {motions: [1200], motion_s: 1.0}
    policies: [move-and-wait]
    links:
      - configs/links/seed_tau10.yaml
  - scenarios:
      - generated: {motions: [1200], motion_s: 1.0}
    policies: [teleprogramming]
    links:
      - configs/links/seed_tau10.yaml
    faults: {n: [100], kinds: [guard_not_met]}
