# Guarded touch (seed §8.1, §8.4.1): the robot approaches the table top with a guarded move,
# touches it at F_contact, slides 5 cm along it under force control (§8.3), lifts off and
# moves on. The model places the table top at z = 0.07 m; in truth it is 8 mm lower, which the
# guarded approach absorbs within its maximum guarded displacement (App. B.5): the command
# succeeds where a pure position move would have stopped short of the surface.
# Program: scenarios/table_touch.tp (what a teleoperator produced for this task).
name: table_touch
description: Guarded approach to a table 8 mm lower than modelled, slide, lift off
program: table_touch.tp   # the written teleprogram a run sends (no live plan)
robot:
  file: ../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}          # top face at z = 0.07
      fixed: true
      friction: 0.5
truth:
  offsets:
    - {object: table, dxyz_m: [0.0, 0.0, -0.008]}
