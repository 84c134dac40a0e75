# The browser error test (web/test/error.test.mjs): table_slide without a plan (a person drives it
# at the browser), whose table is 10 mm lower in truth than modelled. The guarded approach into
# the modelled table may overtravel only 2 x the 2 mm model uncertainty (App. B.5), so it fails at
# the remote ("guard not met"): the station raises the alert, holds the operator, corrects the
# model from the sensed environment and rolls back; she resumes and finishes the task.
name: table_slide_low
description: table_slide for a person, the table 10 mm lower in truth (a guarded move fails)
robot:
  file: ../../configs/robots/puma560.yaml
scene:
  objects:
    - name: table
      shape: {type: box, size_m: [0.6, 0.6, 0.05]}
      pose: {xyz_m: [0.65, -0.15, 0.045]}          # top face at z = 0.07
      fixed: true
      friction: 0.5
truth:
  offsets:
    - {object: table, dxyz_m: [0.0, 0.0, -0.010]}
