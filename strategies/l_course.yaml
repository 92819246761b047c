# Generated from l_course.etr by `etrobo-dsl convert --to yaml`: the same strategy
# (equal IR, the same comments). Edit l_course.etr and run
# `python -m tests.strategies.twins`.
# The seed team's L-course strategy (the seed's design model: docs/facts.md).
# Basic running: straight / curve / sharp-curve sections, each with its own
# Advanced-PID profile (REQ02-09); the double bridge, the barcode + unspecified area
# II, the goal gate, then right-angle parking.
strategy: seed_l_course
robot: nxtrike
course: L
target: 80 s
req: [REQ02, REQ03-05]  # REQ03-05: every motor output is battery-compensated by the runtime
params:
  # REQ01-02: the trace on the bridge covers a fixed distance.
  bridge_trace:
    value: 600 mm
    range: [100 mm, 1500 mm]
    doc: trace on the bridge (REQ01-02)
    req: [REQ01-02]
  # REQ01-04 / REQ01-08 / seed line return: a 60 deg swing found the line within one
  # back-and-forth in 30/30 runs.
  swing:
    value: 60 deg
    range: [10 deg, 80 deg]
    doc: line-return swing width
    req: [REQ01-04, REQ01-08]
  # REQ01-21: how far to back into the right-angle space (the seed: 300 mm; the
  # simulated space, an assumption in L.yaml, needs the rear axle ~350 mm off the line)
  park_depth:
    value: 470 mm
    range: [200 mm, 600 mm]
    doc: right-angle parking back-up
    req: [REQ01-21]
calibration:
  black: sample
  white: sample
  threshold: 50 %
  req: [REQ03-01, REQ03-02, REQ03-03, REQ03-04]
profiles:
  # Seed table: straight P small I small D 0, max/high/low 100/100/84;
  # curve P large I medium D medium, 80/80/32; sharp curve P, I, D large, 65/65/26.
  straight:
    controller: advanced_pid(kp=0.8, ki=0.1, kd=0, max=100 %, high=100 %, low=84 %)
    req: [REQ03-06, REQ03-07, REQ02-09]
  curve:
    controller: advanced_pid(kp=1.4, ki=0.3, kd=0.02, max=80 %, high=80 %, low=32 %)
    req: [REQ03-06, REQ03-07, REQ02-09]
  sharp:
    controller: advanced_pid(kp=1.8, ki=0.6, kd=0.04, max=65 %, high=65 %, low=26 %)
    req: [REQ03-06, REQ03-07, REQ02-09]
  tight:
    controller: pid(kp=1.5, ki=0, kd=0.05, speed=30 %)
    req: [REQ03-06]
  board:
    controller: pid(kp=1, ki=0, kd=0.2, speed=25 %)
    req: [REQ03-06]
  gentle:
    controller: pid(kp=0.6, ki=0, kd=0.05, speed=15 %)
    req: [REQ03-06]
  slow:
    controller: pid(kp=1.2, ki=0, kd=0.03, speed=35 %)
    req: [REQ03-06]
plan:
  # the robot starts with the sensor on the line's middle, up to 5 mm and 2 deg off
  # (sim pose randomization): at full speed the weak straight profile let the sensor
  # drift across the line's right edge before it reacted (1/20); pick the left edge
  # up slowly first. The start pose can also put the sensor just off the line's right
  # edge (the rear axle 5 mm and the heading 2 deg off put it 11 mm off the middle:
  # 3/30 at seed 1000, simulated), where the left-edge trace turns away and circles:
  # `pickup` notices the turn and swings back onto the line (its comment)
  - run: pickup(length=250 mm, turn=30 deg)
    as: start_edge
    req: [REQ02-06, REQ02-09]
  - section: start_straight
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 3000 mm
    req: [REQ02-06, REQ02-09]
  # the sharp profile takes over well inside the curve (s 3000..4765): a profile
  # change resets the trace's integral, which holds the turn; taking over at 4500, just
  # before the exit, the robot went straight on, the sensor crossed the line onto the
  # white beyond it and the robot circled there (2/20 randomized runs, simulated)
  - section: curve_1
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 3900 mm
    req: [REQ02-06, REQ02-09]
  # the sharp-curve profile's lower speed (65 %) to slow down before the bridge. The
  # grey marker at s 4800..4840 (L.yaml) comes 35 mm after the curve, where the robot
  # still heads ~10 deg left of the line: read as the edge (the calibration's 50 %),
  # the trace went straight across it, came off on the white right of the line and
  # circled (1/120 at seed 3000, simulated); at 70 % it reads as the line, and the trace
  # keeps turning left over it (as past the r 250 curve and the parking curve)
  - section: to_bridge
    do: line_trace(edge=left, profile=sharp, threshold=70 %)
    until: course_distance >= 4700 mm
    budget: 15 s
    req: [REQ02-06, REQ02-09]
  - run: double_bridge(trace=bridge_trace)
    as: double_bridge
    req: [REQ01-01, REQ01-02, REQ01-03, REQ01-04]
  - run: area_2
    as: area_2
    budget: 50 s
    req: [REQ02-07, REQ01-05, REQ01-06, REQ01-07, REQ01-08]
  # after area II the line return leaves the sensor on the exit line, near the left
  # curve r 400 (s 8924..9552), but crossing it at up to ~30 deg: pick it up slowly
  # (a faster trace overshoots and loses it); even slowly the sensor crossed the line
  # onto its right side and the trace circled there until the time limit (1/30 at seed
  # 1000, and with the motor time constant at 0.08 s, simulated): `pickup` finds it
  # again (a right turn of 45 deg: the robot may cross the line 30 deg off and turn
  # right to follow it, the exit line itself bends left)
  - run: pickup(length=500 mm, turn=45 deg, slack=80 deg)
    as: rejoin
    req: [REQ02-08, REQ02-09]
  # the goal gate at s 10300
  - section: to_goal
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 10350 mm
    budget: 15 s
    goal: true  # the run time (target 80 s) ends at this item
    req: [REQ02-08, REQ02-09]
  - run: right_angle_parking(depth=park_depth)
    as: right_angle_parking
    req: [REQ01-20, REQ01-21]
machines:
  # Picking the line up slowly, with a retry: the slow left-edge trace runs until it has
  # followed the line for `length`. A left-edge trace with its sensor on the white right of
  # the line turns away from it and circles; the light cannot tell the whites apart (and
  # the noise kept `line_lost` from firing in 1/30 such starts, simulated), the heading
  # can: a right turn of `turn` since the trace began means the line is on the left; the
  # line-return swing, left first, brings the sensor back across it from its right side,
  # onto the black and heading for the left edge again: 80 deg, the steering limit (with
  # the motor time constant at 0.08 s, 60 deg missed the line in 8/30 runs, 80 in 2/30).
  # The swing ends up to 80 deg left of the line, so the trace after it (`resume`) may
  # turn right by that much more to follow it: with the same `turn` it went back into the
  # search, seven times after area II in trial 10 of seed 1000, and the parking began only
  # past its curve (simulated): `resume` allows `turn + slack`, 80 deg more after area II.
  # At the start the slack stays 0: with 80 deg there the trace after the swing drove off
  # the mat's near edge in 4 of 90 runs (seeds 1000, 5000, 9000, simulated). A swing that
  # does not find the line within one back-and-forth tries once more right first, then
  # the trace goes on. A swing ends the moment the sensor sees the line, still turning, the
  # front wheel at the steering limit: with the motor time constant at 0.08 s instead of
  # 0.06 s the robot carried on across the 20 mm line before the trace turned it back, and
  # the trace swung it from side to side, into the search again and again: at the start
  # to the bridge's side (1 of 30 at seed 1000, 2 at 5000), after area II until it found
  # the line heading the wrong way, back towards area II (4 of 30 at seed 1000, 5 at 5000;
  # simulated). The robot stops first (`settle`: wheels stopped, front wheel centring),
  # and the trace starts at rest: at 0.08 s the stop's window is 15 .. 780 ms (the search
  # limit; 10 trials a probe, seed 4), and 0 ms fails as before.
  pickup:
    params:
      length: 250 mm
      turn: 30 deg
      slack: 0 deg
    req: [REQ02-09]
    initial: trace
    states:
      trace:
        do: line_trace(edge=left, profile=gentle)
        transitions:
          - when: distance >= length
            goto: finish
          - when: heading >= turn
            goto: search
      search:
        do: search_line(swing=80 deg, first=left)
        transitions:
          - when: done
            goto: settle
        timeout:  # not found within one back-and-forth
          after: 6 s
          goto: other_way
      other_way:
        do: search_line(swing=80 deg, first=right)
        transitions:
          - when: done
            goto: settle
        timeout:  # not found within one back-and-forth: trace on
          after: 6 s
          goto: resume
      settle:
        do: wait(time=300 ms)  # about four motor time constants at 0.08 s
        transitions:
          - when: done
            goto: resume
      resume:
        do: line_trace(edge=left, profile=gentle)
        transitions:
          - when: distance >= length
            goto: finish
          - when: heading >= turn + slack
            goto: search
      finish: final
  # Line return, the reusable sub-machine (used after the bridge and after area II):
  # swing left and right until the line is seen.
  line_return:
    params:
      width: 60 deg
    req: [REQ01-04, REQ01-08]
    initial: search
    states:
      search:
        do: search_line(swing=width, first=left)
        transitions:
          - when: done
            goto: found
        timeout:  # seed: found within one back-and-forth, 30/30
          after: 6 s
          goto: lost
      found: final
      lost: final
  # Double bridge: rear-wheel stop -> front-lift climb -> trace a fixed distance ->
  # step down -> back up to align -> line return if the line is lost. On the L course
  # (L.yaml) the boards run over s 5091..5891, 10 mm high.
  double_bridge:
    params:
      trace: 600 mm
    req: [REQ01-01, REQ01-02, REQ01-03, REQ01-04]
    initial: approach
    states:
      approach:
        do: line_trace(edge=left, profile=slow)
        transitions:
          - when: wheel_stall(for=200 ms)
            goto: square
        timeout:  # no stall seen: try the climb anyway
          after: 10 s
          goto: square
        req: [REQ01-01]
      # the front wheel is against the bridge (s 5091): re-anchor self-position there, and
      # centre the steering before the surge so that the climb goes straight
      square:
        entry: [reanchor(course_distance=4921 mm)]
        do: drive(steer=0 deg, left=0 %, right=0 %, time=300 ms)
        transitions:
          - when: done
            goto: climb
        req: [REQ01-01]
      climb:
        do: climb_step()
        transitions:
          - when: done
            goto: on_bridge
        req: [REQ01-01]
      on_bridge:
        do: line_trace(edge=left, profile=slow)
        transitions:
          - when: distance >= trace
            goto: step_down
        req: [REQ01-02]
      # the bridge ends at s 5891: drive the rear wheels well off it
      step_down:
        do: straight(distance=230 mm, speed=30 %)
        transitions:
          - when: done
            goto: align
        req: [REQ01-03]
      # back up until the rear wheels meet the bridge's end edge (they stall against it)
      align:
        do: drive(steer=0 deg, left=-30 %, right=-30 %, distance=80 mm)
        transitions:
          - when: wheel_stall(for=150 ms)
            goto: check
          - when: done
            goto: check
        req: [REQ01-03]
      check:
        do: stop()
        transitions:
          - when: line_found
            goto: finish
          - when: done
            goto: ret
        req: [REQ01-04]
      ret:
        do: line_return(width=swing)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-04]
      finish: final
  # Barcode + unspecified area II: read the barcode, plan the route (sqrt(5) rule, first
  # two columns trusted, column 1 corrected for an impossible layout), drive it; on
  # contact (rear-wheel stop) escape at full power; line return afterwards.
  area_2:
    req: [REQ01-05, REQ01-06, REQ01-07, REQ01-08]
    initial: to_curve
    states:
      # the left curve r 250 (s 6041..6434) is at the limit of what the sensor, 230 mm
      # ahead of the rear axle, can follow: a stiffer, slower profile on the curve's outer
      # (right) edge, which also catches the overshoot at the curve's exit. The grey marker
      # at s 6500..6540 (L.yaml) comes 66 mm after the curve, where the robot still heads
      # ~30 deg left of the line: at the calibration's 50 % the grey read as white, the
      # trace kept turning left across the line onto its inner side and circled there
      # (trial 11 of seed 1000, 17 of seed 2000, simulated); at 70 % it reads as the line
      to_curve:
        do: line_trace(edge=right, profile=tight, threshold=70 %)
        transitions:
          - when: course_distance >= 6450 mm
            goto: approach
          # the curve turns the robot 90 deg; a sensor that slips off onto the curve's inner
          # (left) side makes the right-edge trace circle left there (1/30 at seed 0,
          # simulated): well past the curve's 90 deg, swing back onto the line, right first
          # (at -120 deg the swing did not find the line in that run). Only in the curve
          # (s 6041 on): a robot still struggling off the bridge's end (a shorter bridge
          # trace) was sent swinging and dropped a wheel off the bridge's side
          - when: heading <= -150 deg
            if: course_distance >= 6000 mm
            goto: refind
        req: [REQ01-05]
      refind:
        do: search_line(swing=60 deg, first=right)
        transitions:
          - when: done
            goto: approach
        timeout:
          after: 6 s
          goto: approach
        req: [REQ01-05]
      approach:
        do: line_trace(edge=right, profile=board)
        transitions:
          - when: wheel_stall(for=200 ms)
            goto: square
        timeout:
          after: 10 s
          goto: square
        req: [REQ01-05]
      # against the barcode board's edge (s 6734): re-anchor, centre the steering
      square:
        entry: [reanchor(course_distance=6564 mm)]
        do: drive(steer=0 deg, left=0 %, right=0 %, time=300 ms)
        transitions:
          - when: done
            goto: climb
        req: [REQ01-05]
      # the robot arrives ~10 deg to the right of the line (300 mm after a curve it can
      # barely follow), but the rear-wheel stop squares it on the board's edge (seed), so
      # it reads straight on from there
      climb:
        do: climb_step()
        transitions:
          - when: done
            goto: read
        req: [REQ01-05]
      # once the rear wheels are up the sensor is ~15 mm before the start bit (simulated;
      # L.yaml puts the start bit 280 mm after the climb edge). The decoder re-aligns its
      # bit grid on the crossings it sees, so any lead within half a bit (15 mm) of the
      # true one reads right and the window can be no wider than one bit, 30 mm: the
      # robustness report found it at 5 .. 25 mm (seed 4, 3 trials a probe), so the lead
      # sits in its middle (20 mm left 5 mm)
      read:
        do: read_barcode(lead=15 mm) -> layout
        transitions:
          - when: done
            goto: plan
        req: [REQ01-05]
      # from the barcode board (L.yaml: 300 mm wide, 150 mm before the grid) no wheel may leave its
      # side; room_left: L.yaml's mat is empty 700 mm beside the grid; back_out: a layout with no
      # forward route may reverse its quarter circle, 184 mm (docs/mechanisms.md, plan_route)
      plan:
        do: plan_route(layout=layout, board_width=300 mm, board_gap=150 mm, room_left=400 mm, back_out=200 mm) -> route
        transitions:
          - when: done
            goto: drive
        req: [REQ01-06]
      drive:
        do: obstacle_run()
        transitions:
          - when: done
            goto: ret
        req: [REQ01-07]
      ret:
        do: line_return(width=swing)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-08]
      finish: final
  # The obstacle area itself, with the machine-level emergency escape: on contact the
  # rear wheels stop, so drive straight at full power to escape (seed area II).
  obstacle_run:
    req: [REQ01-07]
    initial: follow
    transitions:
      # the guard keeps a robot that is already pushing (escape) from re-entering escape
      - when: wheel_stall(for=300 ms)
        if: distance >= 20 mm
        goto: escape
        req: [REQ01-07]
    states:
      follow:
        do: follow_route(route=route)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-07]
      # pushing against an obstacle that does not give way must not hold the run
      escape:
        do: escape(power=100 %, distance=100 mm)
        transitions:
          - when: done
            goto: finish
        timeout:
          after: 2 s
          goto: finish
        req: [REQ01-07]
      finish: final
  # Right-angle parking (L.yaml: the space is at s 11900..12250, 60..460 mm right of the
  # line, open towards it). The seed turns with steering 67 deg until the encoders read
  # 455/100, backs up 300 mm and turns again. With this robot's 150 mm tread that
  # encoder ratio is a 55 deg front angle, and the space lies to the right: turn left
  # 90 deg away from it (the outer right encoder ends the turn at 470 deg; the R course
  # uses 430), then back straight into it, deep enough that the whole footprint (60 mm
  # behind to 250 mm ahead of the rear axle) is inside; a second turn would drive it
  # out again, so the robot stops there.
  right_angle_parking:
    params:
      depth: 470 mm
    req: [REQ01-20, REQ01-21]
    initial: approach
    states:
      # REQ01-20: know the running position. The left curve r 300 before the space
      # (s 10952..11423) turns the robot 90 deg: re-anchor in its middle, at odometry heading
      # -45 deg (rear axle at s ~11250), where the heading changes a degree every 5 mm (the
      # seed's -85 deg, at the curve's end, is ~20 mm a degree: with the motor time constant
      # at 0.04 s instead of 0.06 s the turn moved ~150 mm, out of the space). Its robustness
      # window is -60 .. -34.5 deg (10 trials a probe, seed 4, simulated); it was -60 .. -43.5
      # while the trace past the curve lost the line on the grey marker (exit_curve)
      approach:
        # the slow, damped board profile: `slow` lost the curve's inner edge in some runs,
        # and `tight` (30 %) let the sensor cut across the line at the curve's exit, onto
        # the white on its far side, in 2/20 randomized runs (simulated)
        do: line_trace(edge=left, profile=board)
        transitions:
          - when: heading <= -45 deg
            goto: exit_curve
            effect: [reanchor(course_distance=11250 mm)]
        req: [REQ01-20]
      # the board profile to the curve's end. The grey marker at s 11500..11540 (L.yaml: 40 mm
      # wide, half way between black and white) lies just past the curve, where the robot
      # still heads ~30 deg left of the line (its sensor is 230 mm ahead of the rear axle):
      # with the threshold at the calibration's 50 % the grey read as the edge, the trace
      # went straight on across it and left it on the white right of the line, then turned
      # away and circled (2/120 at seed 3000, ~1/30 at seeds 1000 and 5000, simulated).
      # At 70 % the grey reads as the line, so the trace keeps turning left over it
      exit_curve:
        do: line_trace(edge=left, profile=board, threshold=70 %)
        transitions:
          - when: course_distance >= 11690 mm
            goto: to_space
        req: [REQ01-20]
      # the turn should start with the rear axle at s ~11955 (simulated): with the turn
      # below the body then stands square in the middle of the space
      to_space:
        do: line_trace(edge=left, profile=slow)
        transitions:
          - when: course_distance >= 11955 mm
            goto: turn_in
            effect: [stop()]
        req: [REQ01-20]
      # the outer right encoder ends the turn at 470 deg: at 430 the robot stood ~9 deg
      # short of square and its tilted footprint overhung the space in 5/20 randomized
      # runs (simulated)
      turn_in:
        do: drive(steer=-55 deg, left=13 %, right=60 %)
        transitions:
          - when: right_encoder >= 470 deg
            goto: back
        req: [REQ01-21]
      back:
        do: straight(distance=-depth, speed=30 %)
        transitions:
          - when: done
            goto: parked
        req: [REQ01-21]
      parked:
        do: wait(time=1500 ms)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-21]
      finish: final
