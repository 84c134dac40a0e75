# Push a block along a wall (live session, seed §6.4): a 0.4 kg block rests on the table against
# a wall. The operator brings one finger of the gripper to the block's back face with a guarded
# approach, pushes decisively (pushing is entered, §6.4.1: in the virtual world the block is then
# rigidly attached to the hand and its table and wall contacts filter the motion, §6.4.2) 8 cm
# along the wall, and pulls back decisively (pushing ends; the finger leaves the block).
#
# Model error: the block is 8 mm farther along x in truth. The generated guarded approach may
# overtravel 2 x the 2 mm model uncertainty (App. B.5), so it fails at the remote ("guard not
# met"); the station rolls back, moves the block to its sensed pose and re-runs the approach,
# which then meets the block; the push follows.
#
# Geometry: table top z = 0.07; wall face y = -0.20; block 5 cm at (0.66, -0.175), epsilon
# (0.1 mm) off the table and the wall in the model (in contact), 0.08 mm off the wall and on the
# table in truth; flange down, fingers across y (6 cm apart): the finger on -y is centred on the block's
# back face (x = 0.635), finger tips 2 cm above the table, the finger's front face 0.01 m ahead of
# the flange axis. The workcell's contact guard is below the block's sliding friction (see below),
# and the push preload is small (B.2: F_push on a P axis offsets the command by F_push / k).
# Run: build/bin/teleprog run --scenario scenarios/push_along_wall.yaml --link configs/links/earth_moon.yaml
name: push_along_wall
description: Live session - push a block 8 cm along a wall (block 8 mm farther in truth)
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
      shape: {type: box, size_m: [0.5, 0.02, 0.08]}
      pose: {xyz_m: [0.65, -0.21, 0.11]}           # on the table, face at y = -0.20
      fixed: true
      friction: 0.3
    - name: block
      shape: {type: box, size_m: [0.05, 0.05, 0.05]}
      pose: {xyz_m: [0.66, -0.1749, 0.0951]}       # epsilon (0.1 mm) off the wall and the table: in contact
      pushable: true
      mass_kg: 0.4
      friction: 0.3
truth:
  offsets:
    - {object: block, dxyz_m: [0.008, -0.00002, -0.0001]}
workcell:
  # The guarded approach onto a pushable object must stop before the object slides: its
  # sliding friction is 0.3 x 0.4 kg x 9.81 = 1.2 N, so the contact guard is 0.8 N. The push
  # preload is 3 N (the default 15 N offsets the arm 3 mm into the block, and the joint
  # tracking-error safety trips before the block moves).
  forces_N: {F_contact: 0.8, F_push: 3}
plan:
  operator:
    speed_m_per_s: 0.05
    input_rate_hz: 30
    tremor_amplitude_m: 0.0001
    seed: 11
  steps:
    - label: up, clear of the wall
      move_to: {pose: {xyz_m: [0.62, -0.12, 0.30], rpy_rad: [3.14159265358979, 0, 0]}}
    - label: behind the block
      move_to: {pose: {xyz_m: [0.58, -0.139, 0.26], rpy_rad: [3.14159265358979, 0, 0]}}
    - label: down, finger tips 2 cm above the table
      move_to: {pose: {xyz_m: [0.58, -0.139, 0.2413], rpy_rad: [3.14159265358979, 0, 0]}}
      until: {pose_reached: {position_m: 0.0005}, timeout_s: 10}
    - label: touch the block's back face
      approach: {direction: [1, 0, 0], max_distance_m: 0.06}
      until: {contact_with: block}
    - label: push it along the wall, decisively and in one go
      push: {direction: [1, 0, 0], distance_m: 0.08}
      # At the input pipeline's top speed (0.1 m/s) the 8 cm take 0.8 s, so the whole push goes
      # out in one stream (max_stream_s 2 s) and the remote pushes without stopping. At the
      # default 0.05 m/s it took two streams: the remote (pushing at its own compliant-motion
      # speed) finished the first, stood pressing the block and started again, and a restart
      # from rest against the wall sometimes turned the block (up to 0.07 rad) and walked it
      # 3 mm off the wall, depending on a few ms of timing.
      speed_m_per_s: 0.1
    - label: pull back, decisively (pushing ends, then the finger leaves the block)
      move_to: {pose: {xyz_m: [0.69, -0.139, 0.2413], rpy_rad: [3.14159265358979, 0, 0]}}
      in_mode: slide
    - label: withdraw
      move_to: {pose: {xyz_m: [0.70, -0.139, 0.30], rpy_rad: [3.14159265358979, 0, 0]}}
