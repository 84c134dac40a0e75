# Peg in hole (live session) through the autonomous insertion procedure (seed §8 high-level
# procedures, docs/workcell.md "Autonomous insertion"). The operator grasps a 16 mm square peg
# from its support, carries it to the fixture, touches the fixture's top face 3 mm beside the
# hole (a guarded approach), and hands over: `insert` sends Insert (peg.tip, hole; axis; depth,
# clearance; F_push), which the workcell runs on its own - press, square-spiral search for the
# drop into the 17 mm hole (0.5 mm clearance per side), compliant insertion 15 mm deep.
#
# Model error: the fixture's riser is 12 mm shorter in truth (riser and the four plate pieces
# that form the hole are 12 mm lower). The generated guarded touch-down may overtravel only
# 2 x 2 mm, so it fails at the remote; the station rolls back (peg still in the hand), moves the
# fixture to its sensed pose and re-runs the touch-down, which meets the plate; then the Insert
# runs. The operator's model does not follow the peg into the hole (the procedure's outcome is
# the remote's; the report's final_object_errors shows the difference).
#
# Geometry: table top z = 0.07. Peg support top 0.09, peg 0.06 long (centre 0.12). Finger tips
# 0.15125 m below the flange close 25 mm above the support (flange 0.14625 m above the peg's
# centre, peg bottom 0.17625 m below the flange). Fixture: riser top 0.102, plate top 0.122
# (model), hole centre (0.73, -0.15), 20 mm deep (its bottom is the riser).
# Run: teleprog run --scenario scenarios/peg_in_hole.yaml --link configs/links/earth_moon.yaml
name: peg_in_hole
description: Live session - grasp a peg, touch the fixture (12 mm lower in truth), autonomous Insert
robot:
  file: ../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}          # top face at z = 0.07
      fixed: true
    - name: support
      shape: {type: box, size_m: [0.03, 0.03, 0.02]}
      pose: {xyz_m: [0.65, -0.15, 0.08]}           # top face at z = 0.09
      fixed: true
    - name: peg
      shape: {type: box, size_m: [0.016, 0.016, 0.06]}
      pose: {xyz_m: [0.65, -0.15, 0.1205]}         # 0.5 mm above the support (resting, in truth)
      movable: true
      mass_kg: 0.05
      friction: 0.3
    - name: riser
      shape: {type: box, size_m: [0.08, 0.08, 0.032]}
      pose: {xyz_m: [0.73, -0.15, 0.086]}          # top face at z = 0.102 (the hole's bottom)
      fixed: true
    # The plate around the 17 mm hole: four 20 mm pieces (west, east, north, south).
    - name: plate_w
      shape: {type: box, size_m: [0.0215, 0.06, 0.02]}
      pose: {xyz_m: [0.71075, -0.15, 0.112]}
      fixed: true
      friction: 0.3
    - name: plate_e
      shape: {type: box, size_m: [0.0215, 0.06, 0.02]}
      pose: {xyz_m: [0.74925, -0.15, 0.112]}
      fixed: true
      friction: 0.3
    - name: plate_n
      shape: {type: box, size_m: [0.017, 0.0215, 0.02]}
      pose: {xyz_m: [0.73, -0.13075, 0.112]}
      fixed: true
      friction: 0.3
    - name: plate_s
      shape: {type: box, size_m: [0.017, 0.0215, 0.02]}
      pose: {xyz_m: [0.73, -0.16925, 0.112]}
      fixed: true
      friction: 0.3
truth:
  offsets:
    - {object: riser, dxyz_m: [0.0, 0.0, -0.012]}
    - {object: plate_w, dxyz_m: [0.0, 0.0, -0.012]}
    - {object: plate_e, dxyz_m: [0.0, 0.0, -0.012]}
    - {object: plate_n, dxyz_m: [0.0, 0.0, -0.012]}
    - {object: plate_s, dxyz_m: [0.0, 0.0, -0.012]}
    - {object: peg, dxyz_m: [0.0, 0.0, -0.0005]}
plan:
  operator:
    speed_m_per_s: 0.06
    input_rate_hz: 30
    tremor_amplitude_m: 0.0002
    seed: 11
  steps:
    - label: above the peg
      move_to: {relative_to: peg, offset_m: [0, 0, 0.20], rpy_rad: [3.14159265358979, 0, 0]}
    - label: fingers around the peg
      move_to: {relative_to: peg, offset_m: [0, 0, 0.14625], rpy_rad: [3.14159265358979, 0, 0]}
      until: {pose_reached: {position_m: 0.0005}, timeout_s: 10}
    - grasp: peg
    - label: lift the peg
      move_to: {pose: {xyz_m: [0.65, -0.15, 0.31], rpy_rad: [3.14159265358979, 0, 0]}}
    - label: over the fixture, 3 mm beside the hole
      move_to: {pose: {xyz_m: [0.733, -0.15, 0.31], rpy_rad: [3.14159265358979, 0, 0]}}
    - label: touch the plate
      approach: {direction: [0, 0, -1], max_distance_m: 0.05}
      until: {contact_with: plate_e}
    - insert: {hole: hole, depth_m: 0.015, clearance_m: 0.0005}
