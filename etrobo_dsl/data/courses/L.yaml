# ET Robocon 2015 Advanced class, L course -- a plausible layout, not the official one.
# docs/facts.md odometry table: start straight 300 cm, curve section 176.5 + 85 before the
# bridge (the 85 cm straight is shortened to 33 cm so area II fits on the mat).
# Frame: x right, y up, mm, origin at the mat's bottom-left corner. See docs/courses.md.
name: L
doc: >-
  L course: double bridge, barcode + unspecified area II, goal gate; after the goal
  right-angle parking.
mat: {width_mm: 5460, height_mm: 3640}
time_limit_s: 120
line:
  width_mm: 20
  start: {x_mm: 400, y_mm: 300, heading_deg: 0}
  path:
    - straight: 3000                         # s 0..3000 start straight (300 cm)
    - arc: {radius_mm: 1124, left_deg: 90}   # s 3000..4765 curve (176.5 cm)
    - straight: 1276                         # s 4765..6041 double bridge on s 5091..5891
    - arc: {radius_mm: 250, left_deg: 90}    # s 6041..6434
    - straight: 1150                         # s 6434..7584 barcode board 6734..7434, barcode 7014..7314
    - gap: {length_mm: 1040, left_mm: -260}  # s 7584..8624 area II (no line); exit line 260 mm to the right
    - straight: 300                          # s 8624..8924
    - arc: {radius_mm: 400, left_deg: 90}    # s 8924..9552
    - straight: 1400                         # s 9552..10952 goal gate at 10300
    - arc: {radius_mm: 300, left_deg: 90}    # s 10952..11423
    - straight: 1500                         # s 11423..12923 right-angle parking space at 11900
start: {at_s_mm: 0}
markers:
  - {at_s_mm: 4800, length_mm: 40}           # before the double bridge
  - {at_s_mm: 6500, length_mm: 40}           # before the barcode board
  - {at_s_mm: 11500, length_mm: 40}          # before right-angle parking
gates:
  - {name: goal, at_s_mm: 10300, width_mm: 700, goal: true}
boards:
  # Double bridge (assumption: geometry unpublished; docs/facts.md suggests ~100 mm wide boards).
  # Two parallel boards 100 mm wide, 800 mm long, 20 mm apart, centred on the line: the
  # rear wheels (tread 150) run on the board centres, the front wheel straddles the gap.
  - name: bridge_left
    height_mm: 10
    frame: {at_s_mm: 5091}
    rect: {length_mm: 800, width_mm: 100, left_mm: 60}
    climb: [entry]
    descent: [exit]
  - name: bridge_right
    height_mm: 10
    frame: {at_s_mm: 5091}
    rect: {length_mm: 800, width_mm: 100, left_mm: -60}
    climb: [entry]
    descent: [exit]
  # Barcode board (assumption): 700 x 300 mm, 10 mm high. Start bit 280 mm after the
  # climb edge, i.e. ~5 cm ahead of the sensor once the rear wheels are up (seed).
  - name: barcode_board
    height_mm: 10
    frame: {at_s_mm: 6734}
    rect: {length_mm: 700, width_mm: 300}
    climb: [entry]
    descent: [exit]
barcodes:
  - name: barcode
    frame: {at_s_mm: 7014}
    bit_mm: 30                               # docs/facts.md: 30 mm per bit
    width_mm: 100
    encodes: area2
grids:
  - name: area2                              # docs/facts.md: 4 x 4 grid of 260 mm cells, 4 obstacles
    frame: {at_s_mm: 7584}                   # middle of the entry side
    cell_mm: 260
    size: 4
    obstacle_mm: 80                          # assumption: 80 mm square blocks at cell centres
    layout: [1, 3, 0, 2]                     # row of the obstacle in columns 0..3
parking:
  - name: right_angle                        # assumption: 350 wide x 400 deep, right of the line
    frame: {at_s_mm: 11900}
    polygon: [[0, -60], [0, -460], [350, -460], [350, -60]]
sections:
  - name: double_bridge
    kind: bridge
    bonus_s: 20                              # assumption (docs/facts.md): L bridge 20 s
    at_s_mm: 4950
    exit_s_mm: 6100
    clear: {on_boards: [bridge_left, bridge_right]}
  - name: area_2
    kind: area
    bonus_s: 65                              # assumption (docs/facts.md): area II (with barcode) 65 s
    at_s_mm: 6600
    exit_s_mm: 8750
    clear: {on_boards: [barcode_board], no_contact: obstacles}
  - name: right_angle_parking
    kind: parking
    bonus_s: 20                              # assumption (docs/facts.md): right-angle parking 20 s
    at_s_mm: 11500
    clear: {parked_in: right_angle, stop_s: 1.0}
