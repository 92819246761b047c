# Test course: a raised board (20 mm step) at the end of a 1 m straight; the line runs
# over it. Climb at the entry edge, descend at the exit edge; the sides are falls.
name: step
doc: A 1 m straight into a 600 x 400 mm board 20 mm high; the line continues over and past it.
mat: {width_mm: 3000, height_mm: 800}
time_limit_s: 120
line:
  start: {x_mm: 300, y_mm: 400, heading_deg: 0}
  path:
    - straight: 2400                          # board on s 1000..1600
boards:
  - name: step
    height_mm: 20
    frame: {at_s_mm: 1000}
    rect: {length_mm: 600, width_mm: 400}
    climb: [entry]
    descent: [exit]
sections:
  - name: step
    kind: other
    at_s_mm: 900
    exit_s_mm: 1900
    clear: {on_boards: [step]}
