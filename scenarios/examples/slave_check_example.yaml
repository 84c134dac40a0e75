# Example scenario with the robot placed in it, for `teleprog world check FILE`: the PUMA 560 at the
# world origin with its gripper pointing down 2 mm above a tall block on a table (the fingers
# straddle the block, 10 mm from each side). Units: metres, radians (Paul RPY).
# For `teleprog world check` only (no plan or program: `teleprog run` refuses it):
#   build/bin/teleprog world check scenarios/examples/slave_check_example.yaml
robot:
  file: ../../configs/robots/puma560.yaml     # relative to this file
  base_pose: {xyz_m: [0.0, 0.0, 0.0]}          # X_WB
  # E (the grasp frame) at (0.5, -0.15, 0.0171), gripper pointing down, branch rdn:
  initial_configuration: [0.000100002, -1.376845409, -0.415711225, 3.141592654, 1.349036020, 0.000100002]
  gripper_opening_m: 0.06
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.8, 0.05]}
      pose: {xyz_m: [0.55, 0.0, -0.075]}       # x in [0.25, 0.85], top face at z = -0.05
    - name: wall
      shape: {type: box, size_m: [0.05, 0.8, 0.3]}
      pose: {xyz_m: [0.625, 0.0, 0.1]}         # face towards the robot at x = 0.6
    - name: block
      shape: {type: box, size_m: [0.04, 0.04, 0.1]}
      pose: {xyz_m: [0.5, -0.15, 0.0001]}      # 0.1 mm above the table
      movable: true
