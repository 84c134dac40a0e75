# T_total / T_task against the one-way delay for both policies on every shipped scenario (their
# own model errors and recoveries, no injected ones), over a pure delay (seed_tau10's shape, the
# delay replaced), with the delays of the LEO relay, earth-moon and acoustic links marked.
# table_miss fails by design (a written program does not recover): its rows say why.
# Run: teleprog sweep --config configs/experiments/all_scenarios.yaml --out out/all_scenarios
name: all_scenarios
description: T_total / T_task vs tau for both policies on every shipped scenario
max_time_s: 3600
plots: [ratio]
marks:
  - {label: acoustic 1 mile, link: configs/links/acoustic_1mile.yaml}
  - {label: earth-moon, link: configs/links/earth_moon.yaml}
  - {label: LEO via TDRSS, link: configs/links/leo_tdrss.yaml}
grids:
  - scenarios:
      - scenarios/corner_slide.yaml
      - scenarios/peg_in_hole.yaml
      - scenarios/pick_and_place.yaml
      - scenarios/push_along_wall.yaml
      - scenarios/push_with_block.yaml
      - scenarios/table_slide.yaml
      - scenarios/tumble.yaml
      - {file: scenarios/table_touch.yaml, program: scenarios/table_touch.tp}
      - {file: scenarios/table_miss.yaml, program: scenarios/table_touch.tp}
    policies: [move-and-wait, teleprogramming]
    links:
      - {profile: configs/links/seed_tau10.yaml, tau_s: [0, 1, 2, 5, 10]}
