# Test course: a straight crossing the Shinkansen loop (two tracks, platform between).
name: train
doc: A 2.6 m straight crossing the train's loop track at s 1050 and 1550.
mat: {width_mm: 3200, height_mm: 1600}
time_limit_s: 120
line:
  start: {x_mm: 200, y_mm: 500, heading_deg: 0}
  path:
    - straight: 2600
train:
  track:
    frame: {x_mm: 1500, y_mm: 600, heading_deg: 90}
    straight_mm: 300
    radius_mm: 250
  length_mm: 400
  width_mm: 80
  speed_mm_s: 320
  speed_range_mm_s: [250, 400]
  phase_mm: 0
sections:
  - name: shinkansen
    kind: shinkansen
    bonus_s: 30
    penalty_s: 30
    at_s_mm: 800
    exit_s_mm: 1900
    clear: {no_contact: train}
