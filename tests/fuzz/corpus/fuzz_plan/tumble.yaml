# Tumble a block by pivoting (live session, seed §5.7 Figure 5, §6.3.8, §8.4.2): the operator
# grasps a 5 cm block, carries it over a plate tilted by 0.3 rad about x (the fingers hold its
# +-y faces, so it turns in the fingers' plane), sets one bottom edge down with a guarded
# approach (edge/face), pivots about that edge until the bottom face lands (face/face: a torque
# guard at the remote), keeps pivoting the same way, decisively, so the block tips onto its
# opposite bottom edge (edge/face: the nearest point jumps across the face; the plane-contact
# pivot turns about the patch edge that stays down), pivots back onto the face (guarded again)
# and releases it flat.
#
# Model error: the plate is 12 mm thinner in truth (its truth pose is 12 mm lower). The generated
# guarded approach of the edge may overtravel 2 x the 2 mm model uncertainty (App. B.5), so it
# fails at the remote ("guard not met"); the station rolls back (the block in the hand, tilted,
# 4 mm below the modelled plate top), moves the plate to its sensed pose and re-runs the
# approach, which then meets the plate; the pivots follow.
# The block is modelled 0.5 mm above the table (the grasp starts without a contact); in truth it
# rests on the table.
#
# Geometry: table top z = 0.07; plate top z = 0.11 (model), 0.098 (truth), centred at (0.60,
# -0.20); the block starts at (0.60, -0.36). The work stays within x = 0.60 m of the PUMA: farther
# out (x >= 0.72 m at these heights) its elbow is nearly stretched and the joint-tracking safety
# trips under the pivot's contact force; a flange tilt about y instead would take joint 5 past its
# 100 degree limit.
# Run: teleprog run --scenario scenarios/tumble.yaml --link configs/links/earth_moon.yaml
name: tumble
description: Live session - tumble a held block edge/face -> face/face -> edge/face -> face/face on a plate 12 mm lower in truth
robot:
  file: ../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}          # top face at z = 0.07
      fixed: true
      friction: 0.5
    - name: plate
      shape: {type: box, size_m: [0.16, 0.16, 0.04]}
      pose: {xyz_m: [0.60, -0.20, 0.09]}           # on the table, top face at z = 0.11
      fixed: true
      friction: 0.5
    - name: block
      shape: {type: box, size_m: [0.05, 0.05, 0.05]}
      pose: {xyz_m: [0.60, -0.36, 0.0955]}         # bottom 0.5 mm above the table
      movable: true
      mass_kg: 0.2
      friction: 0.5
truth:
  offsets:
    - {object: plate, dxyz_m: [0.0, 0.0, -0.012]}
    - {object: block, dxyz_m: [0.0, 0.0, -0.0005]}
plan:
  operator:
    speed_m_per_s: 0.06
    speed_rad_per_s: 0.3
    input_rate_hz: 30
    tremor_amplitude_m: 0.0001
    seed: 7
  steps:
    - label: above the block
      move_to: {relative_to: block, offset_m: [0, 0, 0.20], rpy_rad: [3.14159265358979, 0, 0]}
    - label: fingers around the block
      move_to: {relative_to: block, offset_m: [0, 0, 0.145], rpy_rad: [3.14159265358979, 0, 0]}
      until: {pose_reached: {position_m: 0.0005}, timeout_s: 10}
    - grasp: block
    - label: lift the block
      move_to: {pose: {xyz_m: [0.60, -0.36, 0.30], rpy_rad: [3.14159265358979, 0, 0]}}
    - label: over the plate, tilted
      move_to: {pose: {xyz_m: [0.60, -0.17, 0.30], rpy_rad: [2.84159265358979, 0, 0]}}
    - label: set an edge down on the plate
      approach: {direction: [0, 0, -1], max_distance_m: 0.08}
      until: {contact_with: plate, contact_type: edge/face}
    - label: pivot onto the face
      pivot: {axis: [1, 0, 0], max_angle_rad: 0.45}
      until: {contact_with: plate, contact_type: face/face}
    - label: tip over onto the other edge
      pivot: {axis: [1, 0, 0], angle_rad: 0.2}
      speed_rad_per_s: 0.6     # decisive: 0.02 rad per 30 Hz step beats the 0.01 rad upgrade tolerance
    - label: back onto the face
      pivot: {axis: [-1, 0, 0], max_angle_rad: 0.45}
      until: {contact_with: plate, contact_type: face/face}
    - release
    - label: withdraw straight up
      move_to: {relative_to: block, offset_m: [0, 0, 0.18], rpy_rad: [3.14159265358979, 0, 0]}
