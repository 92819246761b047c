# Test course: unspecified area II alone: a line in, the 4 x 4 grid (no line), a line out
# 260 mm to the right of the entry line.
name: grid
doc: Line in (700 mm), area II (4 x 4 cells of 260 mm, 4 obstacles), line out (800 mm).
mat: {width_mm: 3000, height_mm: 1600}
time_limit_s: 120
line:
  start: {x_mm: 200, y_mm: 900, heading_deg: 0}
  path:
    - straight: 700                           # s 0..700
    - gap: {length_mm: 1040, left_mm: -260}   # s 700..1740 the grid
    - straight: 800                           # s 1740..2540
grids:
  - name: area2
    frame: {at_s_mm: 700}
    cell_mm: 260
    size: 4
    obstacle_mm: 80
    layout: [1, 3, 0, 2]
sections:
  - name: area_2
    kind: area
    at_s_mm: 600
    exit_s_mm: 1900
    clear: {no_contact: obstacles}
