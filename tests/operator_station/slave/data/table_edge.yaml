# Virtual slave test scene: the gripper works beyond the table's far edge (x = 0.58 m); lowering it
# there brings the arm, not the gripper, down onto the table edge. Robot at the world origin.
robot: ../../../../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.38, 0.8, 0.05]}
      pose: {xyz_m: [0.39, 0.0, -0.075]}       # x in [0.2, 0.58], top face at z = -0.05
