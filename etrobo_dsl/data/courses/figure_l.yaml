# Test course: the R course's Figure L board alone (same geometry, see R.yaml).
name: figure_l
doc: A straight onto the Figure L board, the T-junction, leg 2 and the line down the step.
mat: {width_mm: 2400, height_mm: 1800}
time_limit_s: 120
line:
  start: {x_mm: 200, y_mm: 1300, heading_deg: 0}
  path:
    - straight: 1040.6                        # s 0..1041 climb edge at s 600, T at ahead 450.6
    - arc: {radius_mm: 10, right_deg: 90}     # s 1041..1056 the T corner
    - straight: 540                           # s 1056..1596 leg 2, descent edge at s 1546
    - arc: {radius_mm: 200, left_deg: 90}     # s 1596..1910
    - straight: 600                           # s 1910..2510
marks:
  - name: figure_l_t_bar
    frame: {at_s_mm: 600, ahead_mm: 450.6, left_mm: -10, heading_deg: 90}
    path: [{straight: 110}]
boards:
  - name: figure_l
    height_mm: 20
    frame: {at_s_mm: 600}
    polygon: [[0, 150], [0, -132], [338, -132], [338, -500], [630, -500], [630, 150]]
    climb: [0]
    descent: [3]
sections:
  - name: figure_l
    kind: figure_l
    bonus_s: 10
    at_s_mm: 450
    exit_s_mm: 1700
    clear: {on_boards: [figure_l]}
