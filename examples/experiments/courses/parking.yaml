# Right-angle parking alone: the L course's parking space (etrobo_dsl/data/courses/L.yaml,
# assumption 350 wide x 400 deep, right of the line) on a 2 m straight, for
# right_angle_parking.py. Course distances are the L course's minus 10 500 mm.
name: parking
doc: A 2 m straight with the L course's right-angle parking space at s 1400.
mat: {width_mm: 2600, height_mm: 1400}
time_limit_s: 120
line:
  start: {x_mm: 300, y_mm: 900, heading_deg: 0}
  path:
    - straight: 2000
markers:
  - {at_s_mm: 1000, length_mm: 40}
parking:
  - name: right_angle
    frame: {at_s_mm: 1400}
    polygon: [[0, -60], [0, -460], [350, -460], [350, -60]]
sections:
  - name: right_angle_parking
    kind: parking
    bonus_s: 20
    at_s_mm: 1000
    clear: {parked_in: right_angle, stop_s: 1.0}
