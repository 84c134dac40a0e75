# Example scene for `teleprog world check`: a table, a wall standing on it and a block resting on
# the table (face/face contact at epsilon = 0.1 mm). Units: metres, radians (Paul RPY).
# For `teleprog world check` only (a scene without robot, plan or program: `teleprog run`
# refuses it):  build/bin/teleprog world check scenarios/examples/world_check_example.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [1.2, 0.8, 0.05]}
      pose: {xyz_m: [0.0, 0.0, 0.725]}          # top face at z = 0.75
      fixed: true
      friction: 0.4
    - name: wall
      shape: {type: box, size_m: [0.05, 0.8, 0.3]}
      pose: {xyz_m: [0.45, 0.0, 0.9]}            # stands on the table, face at x = 0.425
      fixed: true
    - name: block
      shape:
        type: convex                              # hull of the listed vertices
        vertices_m: [[-0.03, -0.03, -0.03], [0.03, -0.03, -0.03], [-0.03, 0.03, -0.03],
                     [0.03, 0.03, -0.03], [-0.03, -0.03, 0.03], [0.03, -0.03, 0.03],
                     [-0.03, 0.03, 0.03], [0.03, 0.03, 0.03]]
      pose: {xyz_m: [0.2, 0.0, 0.7801], rpy_rad: [0.0, 0.0, 0.3]}   # 0.1 mm above the table
      movable: true
      friction: 0.6
      mass_kg: 0.2
  wanted: [[block, table], [block, wall]]
