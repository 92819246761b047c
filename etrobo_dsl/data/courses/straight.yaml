# Test course: one straight line with a goal gate. Frame and format: docs/courses.md.
name: straight
doc: A 4.4 m straight with a goal gate at 3 m (physics tests, tutorials).
mat: {width_mm: 5000, height_mm: 1000}
time_limit_s: 120
line:
  start: {x_mm: 300, y_mm: 500, heading_deg: 0}
  path:
    - straight: 4400
gates:
  - {name: goal, at_s_mm: 3000, goal: true}
