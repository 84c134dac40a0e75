# The scene schema's example (docs/scene_schema.md, "Convex pieces"): a non-convex L-bracket
# mesh with its convex decomposition, on a table. For `teleprog world check` only (it has no
# plan and no program, so `teleprog run` refuses it):
#   build/bin/teleprog world check scenarios/examples/bracket_example.yaml
name: bracket_example
description: A concave mesh (L-bracket, OBJ in millimetres) with declared convex pieces
robot:
  file: ../../configs/robots/puma560.yaml
  base_pose: {xyz_m: [-1.2, 0.0, 0.0]}         # beside the table (x from -0.6), clear of it at qz
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [1.2, 0.8, 0.05]}
      pose: {xyz_m: [0.0, 0.0, 0.725]}
    - name: bracket
      shape: {type: mesh, file: meshes/bracket.obj, scale: 0.001}
      pose: {xyz_m: [0.0, 0.0, 0.751]}          # 1 mm above the table top (z = 0.75)
      pieces:
        - {type: box, size_m: [0.1, 0.02, 0.01], pose: {xyz_m: [0.05, 0.01, 0.005]}}
        - {type: box, size_m: [0.01, 0.02, 0.09], pose: {xyz_m: [0.005, 0.01, 0.055]}}
      movable: true
  wanted: [[bracket, table]]
