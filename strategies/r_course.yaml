# Generated from r_course.etr by `etrobo-dsl convert --to yaml`: the same strategy
# (equal IR, the same comments). Edit r_course.etr and run
# `python -m tests.strategies.twins`.
# The seed team's R-course strategy (the seed's design model: docs/facts.md).
# Basic running: straight / curve / sharp-curve sections, each with its own
# Advanced-PID profile (REQ02-05); turn back right after the first goal gate R to keep
# the 45 s budget (REQ02-02); then the difficult sections after the goal gate:
# Figure L, Shinkansen, parallel parking.
strategy: seed_r_course
robot: nxtrike
course: R
target: 45 s
req: [REQ02, REQ03-05]  # REQ03-05: every motor output is battery-compensated by the runtime
params:
  # REQ01-11: back-up before the Figure L turn; 0 mm and 30 mm gave 24/30, outside
  # 0..30 mm the robot fell off the board, 15 mm was best (seed experiment, 30 runs each).
  back_up:
    value: 15 mm
    range: [0 mm, 30 mm]
    doc: Figure L back-up before the turn (REQ01-11)
    req: [REQ01-11]
  # REQ01-18: train seen at half its length (20 cm); 25..40 cm/s, so 1 s moves it 25..40 cm.
  train_wait:
    value: 1 s
    range: [0 s, 3 s]
    doc: stand still after the train has passed (REQ01-18)
    req: [REQ01-18]
  # REQ01-21: the seed backs up 49 mm between the two turns; on the simulated space (an
  # assumption, R.yaml) 49 mm leaves the footprint over the space's near side.
  park_back:
    value: 10 mm
    range: [0 mm, 60 mm]
    doc: parallel parking back-up between the turns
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
    req: [REQ03-06, REQ03-07, REQ02-05]
  curve:
    controller: advanced_pid(kp=1.4, ki=0.3, kd=0.02, max=80 %, high=80 %, low=32 %)
    req: [REQ03-06, REQ03-07, REQ02-05]
  sharp:
    controller: advanced_pid(kp=1.8, ki=0.6, kd=0.04, max=65 %, high=65 %, low=26 %)
    req: [REQ03-06, REQ03-07, REQ02-05]
  board:
    controller: pid(kp=0.8, ki=0, kd=0.05, speed=25 %)
    req: [REQ03-06]
  on_board:
    controller: pid(kp=0.6, ki=0, kd=0.05, speed=15 %)
    req: [REQ03-06]
# Sections on the R course (etrobo_dsl/data/courses/R.yaml, docs/courses.md): straight
# s 0..3900, curve r 446 to 4600, straight to 5800, curves r 573 + r 859 to 6850,
# straight to 9000 (first goal gate R at 8800), the return curve r 210 to 9660 (the
# turn back right), straight to 11660 (goal gate at 11400), left half circle r 300,
# straight to Figure L (climb edge 12900). course_distance is the rear axle's; the
# light sensor is 230 mm ahead of it, so each profile switches ~250 mm before the
# sensor reaches the next kind of line.
plan:
  - section: start_straight
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 3600 mm
    req: [REQ02-01, REQ02-05]
  - section: curve_1
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 4450 mm
    req: [REQ02-01, REQ02-05]
  - section: straight_2
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 5500 mm
    req: [REQ02-01, REQ02-05]
  - section: curve_2
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 6700 mm
    req: [REQ02-01, REQ02-05]
  - section: to_gate_r
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 8650 mm
    req: [REQ02-01, REQ02-05]
  - section: gate_r
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 8960 mm
    budget: 20 s  # REQ02-01: first goal gate R (s 8800) within 20 s
    req: [REQ02-01, REQ02-05]
  # REQ02-02: turn back right after the first goal gate R. The return curve (r 210 mm)
  # is tighter than the light sensor, 230 mm ahead of the rear axle, can follow, so
  # the turn is a steady-circle turn of the rear axle on the curve's radius; it ends
  # when the sensor meets the return line again, the robot then heading along it.
  - section: turn_back
    do: circle_turn(angle=200 deg, radius=210 mm, speed=50 %)
    until: line_found and distance >= 400 mm  # etrobo: ignore[W211] a turn that misses the line has left the course
    req: [REQ02-02]
  # out of the turn the robot overshoots the line to its right side; trace the return
  # straight on the line's right edge, slowly (15 %) until it has settled: faster, the
  # trace overshoots again in some randomized runs
  - section: settle
    do: line_trace(edge=right, profile=on_board)
    until: course_distance >= 10100 mm
    req: [REQ02-03, REQ02-05]
  - section: to_goal
    do: line_trace(edge=right, profile=straight)
    until: course_distance >= 11450 mm
    budget: 20 s  # REQ02-03: goal gate (s 11400) within 20 s of the turn
    goal: true  # the run time (target 45 s) ends at this item
    req: [REQ02-03, REQ02-05]
  - section: after_goal
    do: line_trace(edge=right, profile=sharp)
    until: course_distance >= 12200 mm  # odometry runs ~250 mm short after the turn back
    req: [REQ02-04, REQ02-05]
  # counted after the goal (REQ02-04), so not part of the 45 s target
  - run: figure_l(back=back_up)
    as: figure_l
    budget: 30 s
    req: [REQ02-04]
  - run: shinkansen(wait_after=train_wait)
    as: shinkansen
    req: [REQ01-18, REQ01-19]
  - run: parallel_parking(back=park_back)
    as: parallel_parking
    req: [REQ01-20, REQ01-21]
machines:
  # Figure L: the seed's five steps with its numbers (numbered below), with the states
  # this robot and board need around them: centre the steering before the climb, and
  # finish the seed's turn on a steady circle before the trace down the step.
  figure_l:
    params:
      back: 15 mm
    req: [REQ01-09, REQ01-10, REQ01-11, REQ01-12, REQ01-13]
    initial: approach
    states:
      # 1: trace up to the step until the wheels stop against it, then climb. The seed
      # traces the left edge here; this run has traced the right edge since the turn
      # back, so it stays on it and climbs on the right side of the line (REQ01-09).
      approach:
        do: line_trace(edge=right, profile=board)
        transitions:
          - when: wheel_stall(for=200 ms)
            goto: square
        timeout:  # no stall seen: try the climb anyway
          after: 10 s
          goto: square
        req: [REQ01-09]
      # the front wheel is against the climb edge (s 12900): a known place, so re-anchor
      # self-position there (seed: corrected at each difficult section); centre the
      # steering before the surge so that the climb goes straight
      square:
        entry: [reanchor(course_distance=12730 mm)]
        do: drive(steer=0 deg, left=0 %, right=0 %, time=300 ms)
        transitions:
          - when: done
            goto: climb
        req: [REQ01-09]
      # the robot arrives ~10 deg to the right of the line (300 mm of straight after the
      # r 300 curve), but the rear-wheel stop squares it on the climb edge (seed)
      climb:
        do: climb_step()
        transitions:
          - when: done
            goto: find_t
        req: [REQ01-09]
      # 2: on the board, trace to the T-junction and stop. The seed traces the right edge
      # here; after the turn back the sensor sits just left of the line, and the left edge
      # fell off the board far less often in randomized trials (15/16 against 13/16
      # with sensor noise, simulated)
      find_t:
        do: line_trace(edge=left, profile=on_board)
        transitions:
          # the crossbar is one line width (20 mm) deep, so a short run of deep black; the
          # sensor reaches it ~200 mm after the climb, and crossing the line at an angle
          # before that can look like a T, hence the guard. The length cannot have ±10 mm of
          # margin (robustness: 5..15 mm pass, 0 and 20 mm fall later), as the comment at the
          # end of the line tells the robustness report
          - when: t_junction(length=10 mm)  # etrobo: narrow[length] crossing the 20 mm crossbar gives only 15-20 mm of deep black, and near 0 any dark speck reads as the T
            if: distance >= 150 mm
            goto: back
            effect: [stop()]
          - when: distance >= 260 mm
            goto: back
            effect: [stop()]
        req: [REQ01-10]
      # 3: back up 0 deg, -30/-30 for the back-up distance (seed)
      back:
        # the T is a known place (the sensor on the crossbar, the rear axle 230 mm behind):
        # re-anchor self-position there, so what follows does not depend on the climb
        entry: [reanchor(course_distance=13118 mm)]
        do: drive(steer=0 deg, left=-30 %, right=-30 %, distance=back)
        transitions:
          - when: done
            goto: turn
        req: [REQ01-11]
      # 4: the seed's turn: steering 55 deg, L 80 % / R 0 % for 50 mm of travel. Here it
      # changes the heading by only ~20 deg (simulated: the steering is still slewing up
      # from 0 deg), with the rear axle ~190 mm short of leg 2's line (the sensor is 230 mm
      # ahead of it), and a trace cannot bring the axle onto the line in leg 2's 490 mm
      # (it left ~10 deg off, too skewed for the Shinkansen's curve; docs/courses.md).
      # 45 mm, not the seed's 50: the robustness report clears 0..55 mm here (beyond, the
      # circle below overturns), so 50 mm had 5 mm of margin and 45 mm has 10
      turn:
        do: drive(steer=55 deg, left=80 %, right=0 %, distance=45 mm)
        transitions:
          - when: done
            goto: reacquire
        req: [REQ01-12]
      # added between the seed's 4 and 5: finish the turn on a steady circle that ends with
      # the rear axle on leg 2's line heading down it (r 290 from where the seed's turn
      # ends). 66 deg, not the remaining ~70: a fixed angle after the seed's open-loop turn
      # overshoots by the turn's spread, and ending a few degrees short of the line's
      # heading (towards the r 200 curve) gave 20/20 where 70 deg left 4/20 runs too
      # skewed for the Shinkansen's curve (trials -n 20 --randomize all, seeds 0-2).
      # Too little back-up and the front wheel leaves the far edge (edge 4) in this
      # circle, too much and the rear-right wheel leaves leg 1's inner side (edge 1): the
      # seed's back-up window (docs/courses.md, Figure L).
      # The circle ends on its length (325 mm of travel, about what the 67 deg circle ran),
      # not on the heading: the heading is the encoders' difference over the profile's
      # tread, so on a robot whose tread is 10 % smaller the circle turned 11 % too far
      # (150/135) and the robot came off Figure L too skewed for the r 200 curve; the
      # circle's radius follows the front wheel's angle, not the tread, so its length does
      # not (robustness: the tread's window 142.5..165 mm became 127.5..180 mm). The angle
      # is only a backstop (docs/experiments.md, "R's robot items")
      reacquire:
        do: circle_turn(angle=85 deg, radius=290 mm, speed=30 %)
        transitions:
          - when: distance >= 325 mm
            goto: descend
          - when: done
            goto: descend
        req: [REQ01-12]
      # 5: trace the left edge down leg 2 (seed), then straight over the descent edge
      # (s 13846) so that no wheel is still up when the line bends left
      descend:
        # the circle ends at a known place (rear axle ~245 mm down leg 2, s ~13560):
        # re-anchor there; the Shinkansen's and the parking's positions below count from it
        # (13550 keeps the odometry reading a little short, as those positions assume)
        entry: [reanchor(course_distance=13550 mm)]
        # the circle ends ~12 deg short of leg 2's heading with the sensor ~50 mm left of
        # the line: a short trace turns the robot onto it before the straight, which holds
        # the heading the trace leaves (~0.4 deg per mm of trace). Its length is counted
        # from the state's start, not as a course distance: a course distance tied it to
        # the re-anchor above, and the pair cleared only 13545..13565 mm. Beyond either
        # edge of its window (35..50 mm) a Shinkansen stop, counted from that re-anchor,
        # falls on a track (touched the train). Ending the trace at a heading instead
        # (turned 18.5 deg: 15.5..21.5 deg clear) narrowed the tread's window (docs/experiments.md)
        do: line_trace(edge=left, profile=on_board)
        transitions:
          - when: distance >= 45 mm  # etrobo: narrow[distance] the heading it leaves sets where the Shinkansen's stops fall, and the platform between the tracks leaves the robot ~110 mm of slack
            goto: step_down
        req: [REQ01-13]
      step_down:
        do: straight(distance=250 mm, speed=30 %)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-13]
      finish: final
  # Shinkansen: wait before the first track for the sonar to see the train go by, wait
  # 1 s more (seed: 30/30), cross; trace on the platform and stop at the detection
  # position; cross the second track the same way. Positions are the rear axle's on the
  # R course (tracks at s 14732 and 15232, the train 80 mm wide; the front wheel is
  # 170 mm ahead of the rear axle).
  # Re-anchored at the end of Figure L's circle, the odometry reads within ~10 mm here
  # on the nominal run (stops at s ~14375 and ~14885, the turn-in at ~16200; simulated),
  # hence the thresholds below. How the robot came off Figure L moves
  # that by up to ~40 mm, so each stop sits in the middle of its window: the second
  # clears at 14845..14930 mm (robustness), stopping short leaves the robot's tail over
  # the first track
  shinkansen:
    params:
      wait_after: 1 s
    req: [REQ01-18, REQ01-19]
    initial: curve
    states:
      # the left curve r 200 after Figure L is tighter than the sensor can follow:
      # steady-circle turn until the sensor meets the line again; stop there, so that the
      # trace starts with the steering centred (going on at once, the steering was still
      # hard left and the sensor crossed the whole line in some randomized runs)
      curve:
        do: circle_turn(angle=-120 deg, radius=200 mm, speed=40 %)
        transitions:
          - when: line_found and distance >= 250 mm
            goto: settle
            effect: [stop()]
          - when: done
            goto: settle
            effect: [stop()]
      # the sensor has just met the line after the curve: trace slowly until the robot
      # has settled on the line. (Re-anchoring here was tried: where the sensor meets the
      # line moves with the curve's radius, ~2 mm per mm, so the curve became the
      # knife-edge: 195..220 mm)
      settle:
        do: line_trace(edge=right, profile=on_board)
        transitions:
          - when: distance >= 100 mm
            goto: approach
        req: [REQ01-19]
      approach:
        do: line_trace(edge=right, profile=board)
        transitions:
          - when: course_distance >= 14368 mm
            goto: watch_1
            effect: [stop()]
        req: [REQ01-19]
      watch_1:
        do: stop()
        transitions:
          - when: train_passed(within=300 mm)
            goto: wait_1
        timeout:
          after: 15 s
          goto: wait_1
        req: [REQ01-18]
      wait_1:
        do: wait(time=wait_after)
        transitions:
          - when: done
            goto: cross_1
        req: [REQ01-18]
      # straight over the first track until the sensor (230 mm ahead of the rear axle)
      # is ~30 mm past the track's far side; then the trace takes over. The straight
      # holds the heading it starts with, so the shorter it is, the less a skew out of the
      # curve carries onto the platform (300 mm left the sensor off the line in some
      # randomized runs)
      cross_1:
        do: straight(distance=200 mm, speed=60 %)
        transitions:
          - when: done
            goto: platform
        req: [REQ01-18]
      platform:
        do: line_trace(edge=right, profile=on_board)
        transitions:
          - when: course_distance >= 14880 mm
            goto: watch_2
            effect: [stop()]
        req: [REQ01-19]
      watch_2:
        do: stop()
        transitions:
          - when: train_passed(within=300 mm)
            goto: wait_2
        timeout:
          after: 15 s
          goto: wait_2
        req: [REQ01-18, REQ01-19]
      wait_2:
        do: wait(time=wait_after)
        transitions:
          - when: done
            goto: cross_2
        req: [REQ01-18]
      # over the second track and on past the grey marker at s 15700..15740, which an edge
      # trace would take for the line's edge: to a place (the sensor ~60 mm past the
      # marker), not a length, so that where watch_2 stopped does not matter (650 mm from
      # a stop 20 mm short left the sensor on the marker)
      cross_2:
        do: straight(distance=900 mm, speed=60 %)
        transitions:
          - when: course_distance >= 15560 mm
            goto: finish
          - when: done
            goto: finish
        req: [REQ01-18]
      finish: final
  # Parallel parking: turn with steering 67 deg until the encoders read 455/100, back up,
  # repeat the turn (seed: 27/30). On this course the space is on the left of the line
  # (R.yaml: s 15900..16500, 110..460 mm left), so the turn is mirrored (-67 deg, the
  # right wheel the outer one). Two such turns leave the robot facing back along the
  # line, ~230 mm to its left, minus the back-up. With this robot's 150 mm tread the
  # seed's 455/100 encoder ratio is a 117 mm radius, i.e. a 55 deg front angle (67 deg
  # would make the inner wheel stand still), so the front angle follows the ratio; the
  # outer (right) encoder ends each turn, at 415 deg: the steering keeps turning while it
  # slews back, and 455 deg overturned the pair by ~10 deg (simulated, default seed); a
  # robot with a 10 % shorter wheelbase turns tighter for the same encoder travel, and at
  # 430 deg it did not stop inside the space (robustness, robot:geometry.wheelbase_mm);
  # 415 deg parks it there and widens the tread's window (127.5..180 -> 120..180 mm)
  parallel_parking:
    params:
      back: 10 mm
    req: [REQ01-20, REQ01-21]
    initial: approach
    states:
      approach:
        do: line_trace(edge=right, profile=board)
        transitions:
          - when: course_distance >= 16200 mm
            goto: turn_in
            effect: [stop()]
        req: [REQ01-20]
      turn_in:
        do: drive(steer=-55 deg, left=13 %, right=60 %)
        transitions:
          - when: right_encoder >= 415 deg
            goto: back
        req: [REQ01-21]
      back:
        do: straight(distance=-back, speed=30 %)
        transitions:
          - when: done
            goto: turn_out
        req: [REQ01-21]
      turn_out:
        do: drive(steer=-55 deg, left=13 %, right=60 %)
        transitions:
          - when: right_encoder >= 415 deg
            goto: parked
        req: [REQ01-21]
      parked:
        do: wait(time=1500 ms)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-21]
      finish: final
