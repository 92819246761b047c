# Test course: a full circle of 700 mm radius driven counter-clockwise.
name: circle
doc: One circle of 700 mm radius (4398 mm), left curve; for curve gains and turning tests.
mat: {width_mm: 2000, height_mm: 2000}
time_limit_s: 120
line:
  start: {x_mm: 1000, y_mm: 300, heading_deg: 0}
  path:
    - arc: {radius_mm: 700, left_deg: 360}
