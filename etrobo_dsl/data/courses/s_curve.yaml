# Test course: an S-curve (left 90, right 180, left 90 at 400 mm radius) between straights.
name: s_curve
doc: Straight, S-curve of 400 mm radius arcs (left 90, right 180, left 90), straight.
mat: {width_mm: 4000, height_mm: 2200}
time_limit_s: 120
line:
  start: {x_mm: 300, y_mm: 1100, heading_deg: 0}
  path:
    - straight: 600                           # s 0..600
    - arc: {radius_mm: 400, left_deg: 90}     # s 600..1228
    - arc: {radius_mm: 400, right_deg: 180}   # s 1228..2485
    - arc: {radius_mm: 400, left_deg: 90}     # s 2485..3113
    - straight: 600                           # s 3113..3713
gates:
  - {name: goal, at_s_mm: 3600, goal: true}
