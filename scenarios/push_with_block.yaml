# Push a block with a held block (live session, seed §6.4 with a grasped object as the pusher):
# the operator grasps block A, lifts it 5 mm off the table, brings its front face to block B's
# back face with a guarded approach, pushes B decisively 4 cm (pushing is entered: in the virtual
# world B is attached to the hand and A rides along, both with their contacts wanted; B's table
# contact filters the motion), pulls back decisively and puts A back on the table.
#
# Model error: B is 8 mm farther along x in truth. The generated guarded approach may overtravel
# 2 x the 2 mm model uncertainty (App. B.5), so it fails at the remote ("guard not met"); the
# station rolls back (A in the hand), moves B to its sensed pose and re-runs the approach, which
# then meets B; the push follows.
#
# Geometry: table top z = 0.07; A (5 cm, 0.2 kg) at (0.55, -0.15), B (5 cm, 0.4 kg, pushable) at
# (0.66, -0.15), its back face at x = 0.635; flange down, 0.145 m above A's centre when grasping.
# The workcell's contact guard is below B's sliding friction (0.3 x 0.4 kg x 9.81 = 1.2 N) and the
# push preload is small (as in push_along_wall.yaml).
# Run: build/bin/teleprog run --scenario scenarios/push_with_block.yaml --link configs/links/earth_moon.yaml
name: push_with_block
description: Live session - push a block 4 cm with a held block (pushed block 8 mm farther in truth)
robot:
  file: ../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}          # top face at z = 0.07
      fixed: true
      friction: 0.3
    - name: pusher
      shape: {type: box, size_m: [0.05, 0.05, 0.05]}
      pose: {xyz_m: [0.55, -0.15, 0.0955]}         # bottom 0.5 mm above the table
      movable: true
      mass_kg: 0.2
      friction: 0.3
    - name: block
      shape: {type: box, size_m: [0.05, 0.05, 0.05]}
      pose: {xyz_m: [0.66, -0.15, 0.0951]}         # epsilon (0.1 mm) above the table: in contact
      pushable: true
      mass_kg: 1.0
      friction: 0.4
truth:
  offsets:
    - {object: pusher, dxyz_m: [0.0, 0.0, -0.0005]}
    - {object: block, dxyz_m: [0.008, 0.0, -0.0001]}
workcell:
  forces_N: {F_contact: 2.0, F_push: 6}
plan:
  operator:
    speed_m_per_s: 0.05
    input_rate_hz: 30
    tremor_amplitude_m: 0.0001
    seed: 13
  steps:
    - label: above the pusher
      move_to: {relative_to: pusher, offset_m: [0, 0, 0.20], rpy_rad: [3.14159265358979, 0, 0]}
    - label: fingers around the pusher
      move_to: {relative_to: pusher, offset_m: [0, 0, 0.145], rpy_rad: [3.14159265358979, 0, 0]}
      until: {pose_reached: {position_m: 0.0005}, timeout_s: 10}
    - grasp: pusher
    - label: lift it 5 mm
      move_to: {pose: {xyz_m: [0.55, -0.15, 0.2455], rpy_rad: [3.14159265358979, 0, 0]}}
      until: {pose_reached: {position_m: 0.0003}, timeout_s: 10}
    - label: touch the block's back face with it
      approach: {direction: [1, 0, 0], max_distance_m: 0.08}
      until: {contact_with: block}
    - label: push the block, decisively
      push: {direction: [1, 0, 0], distance_m: 0.04}
      # Decisive (0.1 m/s, the input pipeline's top speed): the held pusher stands pressed
      # against the block for less time before the remote's push starts, and the push lands
      # where the model has it more reliably (the pushed block's sideways slip, which the
      # kinematic model cannot predict, seed §6.4.1, stays within 2.3 mm on the shipped links).
      speed_m_per_s: 0.1
    - label: pull back, decisively (pushing ends, then the pusher leaves the block)
      move_to: {pose: {xyz_m: [0.60, -0.15, 0.2455], rpy_rad: [3.14159265358979, 0, 0]}}
      in_mode: slide
    - label: set the pusher down
      approach: {direction: [0, 0, -1], max_distance_m: 0.02}
      until: {contact_with: table}
    - release
    - label: withdraw
      move_to: {pose: {xyz_m: [0.60, -0.15, 0.30], rpy_rad: [3.14159265358979, 0, 0]}}
