# Pick and place (live session): the scripted operator grasps a 5 cm block from the table, lifts
# it, carries it 14 cm over a stand and sets it down on the stand with a guarded approach, then
# releases it and withdraws. The station generates every command from the operator's motion.
#
# Model error: the stand is 12 mm shorter in truth than in the model (its truth pose is 12 mm
# lower). The generated guarded set-down may overtravel 2 x the 2 mm model uncertainty (App.
# B.5), so it fails at the remote ("guard not met"); the station holds the operator, requests the
# environment, rolls the virtual world back to where the workcell stopped (the block still in
# the hand, 4 mm below the modelled stand top), moves the stand to its sensed pose and re-runs
# the set-down, which then meets the stand.
# The block is modelled 0.5 mm above the table (so that the grasp starts without a contact); in
# truth it rests on the table.
#
# Geometry: table top z = 0.07; the flange points down; the finger tips are 0.15125 m below the
# flange; the fingers (6 cm apart) straddle the block along y and close 18.75 mm above its
# bottom (flange 0.145 m above the block's centre); the held block's bottom is 0.17 m below the
# flange. Stand top z = 0.11 (model), 0.098 (truth).
# Run: teleprog run --scenario scenarios/pick_and_place.yaml --link configs/links/earth_moon.yaml
name: pick_and_place
description: Live session - grasp a block, carry it onto a stand (12 mm lower in truth), release
robot:
  file: ../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}          # top face at z = 0.07
      fixed: true
      friction: 0.5
    - name: stand
      shape: {type: box, size_m: [0.10, 0.10, 0.04]}
      pose: {xyz_m: [0.74, -0.15, 0.09]}           # on the table, top face at z = 0.11
      fixed: true
      friction: 0.5
    - name: block
      shape: {type: box, size_m: [0.05, 0.05, 0.05]}
      pose: {xyz_m: [0.60, -0.15, 0.0955]}         # bottom 0.5 mm above the table
      movable: true
      mass_kg: 0.2
      friction: 0.5
truth:
  offsets:
    - {object: stand, dxyz_m: [0.0, 0.0, -0.012]}
    - {object: block, dxyz_m: [0.0, 0.0, -0.0005]}
plan:
  operator:
    speed_m_per_s: 0.06
    input_rate_hz: 30
    tremor_amplitude_m: 0.0002
    seed: 5
  steps:
    - label: above the block
      move_to: {relative_to: block, offset_m: [0, 0, 0.20], rpy_rad: [3.14159265358979, 0, 0]}
    - label: fingers around the block
      move_to: {relative_to: block, offset_m: [0, 0, 0.145], rpy_rad: [3.14159265358979, 0, 0]}
      until: {pose_reached: {position_m: 0.0005}, timeout_s: 10}
    - grasp: block
    - label: lift the block
      move_to: {pose: {xyz_m: [0.60, -0.15, 0.30], rpy_rad: [3.14159265358979, 0, 0]}}
    - label: carry it over the stand
      move_to: {pose: {xyz_m: [0.74, -0.15, 0.30], rpy_rad: [3.14159265358979, 0, 0]}}
    - label: set it down on the stand
      approach: {direction: [0, 0, -1], max_distance_m: 0.05}
      until: {contact_with: stand}
    - release
    - label: withdraw
      move_to: {pose: {xyz_m: [0.74, -0.15, 0.32], rpy_rad: [3.14159265358979, 0, 0]}}
