# A guarded move that cannot succeed (seed §4.8, §4.9): the modelled table top is at z = 0.07 m,
# but in truth the table stands 12 cm lower, beyond the program's maximum guarded displacement
# (Tolerance: 3 cm). The workcell's guarded approach travels its maximum displacement without
# meeting F_contact, stops, reports "guard not met", discards the rest of the teleprogram and
# waits for the operator. Run with scenarios/table_touch.tp.
name: table_miss
description: Table 12 cm lower than modelled; the guarded approach fails and is reported
program: table_touch.tp   # the written teleprogram a run sends (no live plan)
robot:
  file: ../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}
      fixed: true
      friction: 0.5
truth:
  offsets:
    - {object: table, dxyz_m: [0.0, 0.0, -0.12]}
