# Test course: a raised barcode board (start bit, 8 data bits, stop bit, 30 mm each) on a
# straight. The bits encode the layout [1, 3, 0, 2] -> 01 11 00 10.
name: barcode
doc: A 500 mm straight, the barcode board (bits at s 780..1080), then a 1 m straight.
mat: {width_mm: 3000, height_mm: 800}
time_limit_s: 120
line:
  start: {x_mm: 300, y_mm: 400, heading_deg: 0}
  path:
    - straight: 2200                          # board on s 500..1200
boards:
  - name: barcode_board
    height_mm: 10
    frame: {at_s_mm: 500}
    rect: {length_mm: 700, width_mm: 300}
    climb: [entry]
    descent: [exit]
barcodes:
  - name: barcode
    frame: {at_s_mm: 780}
    bit_mm: 30
    width_mm: 100
    layout: [1, 3, 0, 2]
