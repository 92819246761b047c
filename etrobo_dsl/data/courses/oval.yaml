# Test oval for tutorials: two 1.2 m straights joined by half circles of 600 mm radius,
# driven counter-clockwise (left curves). One lap is 6170 mm.
name: oval
doc: Tutorial oval, 6.17 m a lap, left curves of 600 mm radius; goal gate after one lap.
mat: {width_mm: 3000, height_mm: 1800}
time_limit_s: 120
line:
  start: {x_mm: 900, y_mm: 300, heading_deg: 0}
  path:
    - straight: 1200                          # s 0..1200
    - arc: {radius_mm: 600, left_deg: 180}    # s 1200..3085
    - straight: 1200                          # s 3085..4285
    - arc: {radius_mm: 600, left_deg: 180}    # s 4285..6170
gates:
  - {name: goal, at_s_mm: 6000, goal: true}
