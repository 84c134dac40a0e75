# A live session (the station closes the loop, issue "closing the loop" items 1-2): the scripted
# operator works in the virtual world and the station generates and sends the commands (no
# written teleprogram). The gripper (modelled at the station as one box around the fingers,
# "tool", held at the flange E) starts flange down at (0.65, -0.15, 0.30), its finger tips
# 0.151 m below E, i.e. 0.079 m above the modelled table top (z = 0.07). The operator approaches
# the table with the fingers (guarded approach), slides 5 cm along it in slide mode and lifts off.
# In truth the table is 2 mm lower than modelled: the generated guarded move absorbs it (its
# maximum overtravel is 2 x the 2 mm model uncertainty, App. B.5) and the contact reports the
# sensed table pose, which corrects the model once the tool has lifted off.
# Run: teleprog run --scenario scenarios/table_slide.yaml --link configs/links/lan.yaml
# (the scenario has a plan: and no --program is given, so the live session runs).
name: table_slide
description: Live session - guarded approach to the table, 5 cm slide, lift off (commands generated)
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
    - {object: table, dxyz_m: [0.0, 0.0, -0.002]}
plan:
  operator:
    speed_m_per_s: 0.05
    input_rate_hz: 30
    tremor_amplitude_m: 0.0002
    seed: 3
  steps:
    - label: down towards the table
      move_to: {pose: {xyz_m: [0.65, -0.15, 0.24], rpy_rad: [3.14159265358979, 0, 0]}}  # flange down
    - label: touch the table
      approach: {direction: [0, 0, -1], max_distance_m: 0.05}
      until: {contact_with: table}
    - label: slide along the table
      slide: {direction: [1, 0, 0], distance_m: 0.05}
    - label: lift off
      move_to: {pose: {xyz_m: [0.70, -0.15, 0.27], rpy_rad: [3.14159265358979, 0, 0]}}  # flange down
      in_mode: slide
