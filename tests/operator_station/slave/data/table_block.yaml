# Virtual slave test scene: the PUMA 560 at the world origin, a table in front of it whose top face
# is at z = -0.05 m, a wall standing on the far end of the table and a tall block on the table
# (0.1 mm above it), to be grasped from above. Units: metres, radians (Paul RPY).
robot:
  file: ../../../../configs/robots/puma560.yaml
  base_pose: {xyz_m: [0.0, 0.0, 0.0]}
  initial_configuration: qz
  gripper_opening_m: 0.06
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.8, 0.05]}
      pose: {xyz_m: [0.55, 0.0, -0.075]}       # x in [0.25, 0.85], top face at z = -0.05
    - name: wall
      shape: {type: box, size_m: [0.05, 0.8, 0.3]}
      pose: {xyz_m: [0.625, 0.0, 0.1]}         # on the table, its face towards the robot at x = 0.6
    - name: block
      shape: {type: box, size_m: [0.04, 0.04, 0.1]}
      pose: {xyz_m: [0.5, -0.15, 0.0001]}      # bottom face 0.1 mm above the table top
      movable: true
