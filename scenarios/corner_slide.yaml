# Slide a block into a corner and along it (live session, two-contact slide: seed §6.3.7
# Procedure 1 at the station, hybrid force/position control at the remote). The operator grasps
# a 5 cm block, sets it down on the table (guarded approach), slides it along the table into the
# wall (a guarded slide into a new contact, §8.4.1), then slides it 5 cm along the corner that
# the table and the wall form - two face/face contacts, two force-controlled directions
# (AssignMode (F, P, F, F, F, P)) - and releases it there.
#
# Model error: the wall stands 10 mm farther away in truth. The generated guarded slide into the
# wall may overtravel only 2 x 2 mm (App. B.5), so it fails at the remote ("guard not met"); the
# station holds the operator, takes the sensed environment from the workcell's error report (the
# failure's alert), rolls the virtual world back (the block in the hand, on the table, 4 mm past
# the modelled wall face), moves the wall to its sensed pose, re-runs the set-down (the rollback leaves the table contact a fraction of a mm open) and
# the slide, which then meets the wall; the corner slide follows.
# The block is modelled 0.5 mm above the table (the grasp starts without a contact); in truth it
# rests on the table.
#
# Geometry: table top z = 0.07; flange down, 0.145 m above the block's centre when grasping
# (fingers across y, closing 18.75 mm above the block's bottom). Wall face x = 0.71 (model),
# 0.72 (truth); the block ends against the true wall at x = 0.695, y = -0.20.
# Run: build/bin/teleprog run --scenario scenarios/corner_slide.yaml --link configs/links/earth_moon.yaml
name: corner_slide
description: Live session - slide a block into the table/wall corner (wall 10 mm farther in truth) and along it
robot:
  file: ../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}          # top face at z = 0.07
      fixed: true
      friction: 0.3
    - name: wall
      shape: {type: box, size_m: [0.02, 0.30, 0.08]}
      pose: {xyz_m: [0.72, -0.15, 0.11]}           # on the table, face at x = 0.71
      fixed: true
      friction: 0.3
    - name: block
      shape: {type: box, size_m: [0.05, 0.05, 0.05]}
      pose: {xyz_m: [0.60, -0.15, 0.0955]}         # bottom 0.5 mm above the table
      movable: true
      mass_kg: 0.2
      friction: 0.3
truth:
  offsets:
    - {object: wall, dxyz_m: [0.010, 0.0, 0.0]}
    - {object: block, dxyz_m: [0.0, 0.0, -0.0005]}
plan:
  operator:
    speed_m_per_s: 0.05
    input_rate_hz: 30
    tremor_amplitude_m: 0.0002
    seed: 9
  steps:
    - label: above the block
      move_to: {relative_to: block, offset_m: [0, 0, 0.20], rpy_rad: [3.14159265358979, 0, 0]}
    - label: fingers around the block
      move_to: {relative_to: block, offset_m: [0, 0, 0.145], rpy_rad: [3.14159265358979, 0, 0]}
      until: {pose_reached: {position_m: 0.0005}, timeout_s: 10}
    - grasp: block
    - label: set it down on the table
      approach: {direction: [0, 0, -1], max_distance_m: 0.02}
      until: {contact_with: table}
    - label: slide into the wall
      slide: {direction: [1, 0, 0], max_distance_m: 0.15}
      until: {contact_with: wall, contact_type: face/face}
    - label: along the corner
      slide: {direction: [0, -1, 0], distance_m: 0.05}
    - release
    - label: withdraw
      move_to: {pose: {xyz_m: [0.66, -0.20, 0.30], rpy_rad: [3.14159265358979, 0, 0]}}
