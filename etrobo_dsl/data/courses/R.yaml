# ET Robocon 2015 Advanced class, R course -- a plausible layout, not the official one.
# Lengths follow one public team's odometry table (docs/facts.md): first straight 390 cm,
# curve 70, straight 80 (lengthened to 120 here to leave room for the sections after the
# goal), curve 60 + 45, straight 100 + 115, return curve 66, then the straight to the goal.
# Frame: x right, y up, mm, origin at the mat's bottom-left corner. See docs/courses.md.
name: R
doc: >-
  R course: first goal gate R, the return curve (turn back right), the goal gate; after
  the goal Figure L, Shinkansen and parallel parking.
mat: {width_mm: 5460, height_mm: 3640}      # docs/facts.md: mat about 5460 x 3640 mm
time_limit_s: 120                           # docs/facts.md: 120 s per run
line:
  width_mm: 20                              # docs/facts.md: black line 20 mm wide
  start: {x_mm: 5060, y_mm: 300, heading_deg: 180}
  path:
    - straight: 3900                        # s 0..3900 first straight (390 cm)
    - arc: {radius_mm: 446, right_deg: 90}  # s 3900..4600 curve (70 cm)
    - straight: 1200                        # s 4600..5800
    - arc: {radius_mm: 573, right_deg: 60}  # s 5800..6400 curve (60 cm)
    - arc: {radius_mm: 859, right_deg: 30}  # s 6400..6850 curve (45 cm)
    - straight: 2150                        # s 6850..9000 straights (100 + 115 cm); first goal gate R at 8800
    - arc: {radius_mm: 210, right_deg: 180} # s 9000..9660 return curve (66 cm): the turn back right
    - straight: 2000                        # s 9660..11660 straight to the goal gate (at 11400)
    - arc: {radius_mm: 300, left_deg: 180}  # s 11660..12602 after the goal
    - straight: 738                         # s 12602..13341 Figure L: climb edge at 12900, stem to the T
    - arc: {radius_mm: 10, right_deg: 90}   # s 13341..13356 the T-junction corner (turn right)
    - straight: 540                         # s 13356..13896 down leg 2; descent edge at s 13846
    - arc: {radius_mm: 200, left_deg: 90}   # s 13896..14210
    - straight: 2472                        # s 14210..16683 Shinkansen tracks at 14732 and 15232, parking
start: {at_s_mm: 0}                         # robot rear-axle centre at s = 0, heading along the line
marks:
  - name: figure_l_t_bar                    # the T's left stub (the right branch is the main line)
    frame: {at_s_mm: 12900, ahead_mm: 450.6, left_mm: -10, heading_deg: 90}
    path: [{straight: 110}]
markers:                                    # grey markers before the sections (docs/facts.md: intermediate reflectance)
  - {at_s_mm: 12640, length_mm: 40}         # before Figure L
  - {at_s_mm: 14300, length_mm: 40}         # before the Shinkansen
  - {at_s_mm: 15700, length_mm: 40}         # before parallel parking
gates:
  - {name: first_gate_R, at_s_mm: 8800, width_mm: 700}
  - {name: goal, at_s_mm: 11400, width_mm: 700, goal: true}
boards:
  # Figure L (assumption: geometry unpublished). Frame at the climb edge, heading along the
  # stem; points are [ahead_mm, left_mm]. Leg 1 (282 wide, 630 long) carries the stem to
  # the T at ahead 450.6; leg 2 (294 wide, ahead 336..630) runs to the right along the
  # T's right branch. Sized so that the seed's back-up window shows (docs/courses.md).
  # Edges: 0 climb (entry), 1 inner-corner side of leg 1, 2 inner side of leg 2,
  # 3 end of leg 2 (descent), 4 far edge, 5 left side of leg 1.
  - name: figure_l
    height_mm: 20                           # assumption: one step of 20 mm (docs/facts.md: 10-20)
    frame: {at_s_mm: 12900}
    polygon: [[0, 150], [0, -132], [336, -132], [336, -500], [630, -500], [630, 150]]
    climb: [0]
    descent: [3]
parking:
  - name: parallel                          # assumption: 600 x 350 mm space left of the line
    frame: {at_s_mm: 15900}
    rect: {length_mm: 600, width_mm: 350, left_mm: 285}
train:
  track:                                    # loop crossing the line twice (two tracks, platform between)
    frame: {x_mm: 3300, y_mm: 850, heading_deg: 90}
    straight_mm: 300
    radius_mm: 250
  length_mm: 400                            # docs/facts.md: train about 40 cm long
  width_mm: 80                              # assumption
  speed_mm_s: 320                           # nominal; docs/facts.md: 25-40 cm/s by its batteries
  speed_range_mm_s: [250, 400]
  phase_mm: 0
sections:
  - name: figure_l
    kind: figure_l
    bonus_s: 10                             # assumption (docs/facts.md): R Figure L 10 s
    at_s_mm: 12750
    exit_s_mm: 14000
    clear: {on_boards: [figure_l]}          # climbed (all wheels up) and left over the descent edge
  - name: shinkansen
    kind: shinkansen
    bonus_s: 30                             # docs/facts.md: Shinkansen +30 s
    penalty_s: 30                           # docs/facts.md: touching the train -30 s
    at_s_mm: 14450
    exit_s_mm: 15500
    clear: {no_contact: train}
  - name: parallel_parking
    kind: parking
    bonus_s: 10                             # assumption (docs/facts.md): parallel parking 10 s
    at_s_mm: 15600
    clear: {parked_in: parallel, stop_s: 1.0}
