# Tutorial oval with a step: the `oval` (two 1.2 m straights, half circles of 600 mm
# radius, counter-clockwise) with a 20 mm board on the second straight; the line runs
# over it. Climb at the entry edge, descend at the exit edge; the sides are falls.
name: oval_step
doc: The tutorial oval (6.17 m a lap) with a 500 x 400 mm board 20 mm high on the second straight (s 3385..3885).
mat: {width_mm: 3000, height_mm: 1800}
time_limit_s: 120
line:
  start: {x_mm: 900, y_mm: 300, heading_deg: 0}
  path:
    - straight: 1200                          # s 0..1200
    - arc: {radius_mm: 600, left_deg: 180}    # s 1200..3085
    - straight: 1200                          # s 3085..4285, board on s 3385..3885
    - arc: {radius_mm: 600, left_deg: 180}    # s 4285..6170
boards:
  - name: step
    height_mm: 20
    frame: {at_s_mm: 3385}
    rect: {length_mm: 500, width_mm: 400}
    climb: [entry]
    descent: [exit]
gates:
  - {name: goal, at_s_mm: 6000, goal: true}
sections:
  - name: step
    kind: other
    bonus_s: 10
    at_s_mm: 3285
    exit_s_mm: 4085
    clear: {on_boards: [step]}
