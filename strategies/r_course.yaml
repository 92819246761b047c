# Generated from r_course.etr by `etrobo-dsl convert --to yaml`: the same strategy
# (equal IR). The reasons behind the numbers are the comments in r_course.etr.
strategy: seed_r_course
robot: nxtrike
course: R
target: 45 s
req: [REQ02, REQ03-05]
params:
  back_up:
    value: 15 mm
    range: [0 mm, 30 mm]
    doc: Figure L back-up before the turn (REQ01-11)
    req: [REQ01-11]
  train_wait:
    value: 1 s
    range: [0 s, 3 s]
    doc: stand still after the train has passed (REQ01-18)
    req: [REQ01-18]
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
    budget: 20 s
    req: [REQ02-01, REQ02-05]
  - section: turn_back
    do: circle_turn(angle=200 deg, radius=210 mm, speed=50 %)
    until: line_found and distance >= 400 mm
    req: [REQ02-02]
  - section: settle
    do: line_trace(edge=right, profile=on_board)
    until: course_distance >= 10100 mm
    req: [REQ02-03, REQ02-05]
  - section: to_goal
    do: line_trace(edge=right, profile=straight)
    until: course_distance >= 11450 mm
    budget: 20 s
    req: [REQ02-03, REQ02-05]
  - section: after_goal
    do: line_trace(edge=right, profile=sharp)
    until: course_distance >= 12200 mm
    req: [REQ02-04, REQ02-05]
  - run: figure_l(back=back_up)
    as: figure_l
    budget: 30 s  # etrobo: ignore[E401] counted after the goal gate, not part of the 45 s run time
    req: [REQ02-04]
  - run: shinkansen(wait_after=train_wait)
    as: shinkansen
    req: [REQ01-18, REQ01-19]
  - run: parallel_parking(back=park_back)
    as: parallel_parking
    req: [REQ01-20, REQ01-21]
machines:
  figure_l:
    params:
      back: 15 mm
    req: [REQ01-09, REQ01-10, REQ01-11, REQ01-12, REQ01-13]
    initial: approach
    states:
      approach:
        do: line_trace(edge=right, profile=board)
        transitions:
          - when: wheel_stall(for=200 ms)
            goto: square
        timeout:
          after: 10 s
          goto: square
        req: [REQ01-09]
      square:
        entry: [reanchor(course_distance=12730 mm)]
        do: drive(steer=0 deg, left=0 %, right=0 %, time=300 ms)
        transitions:
          - when: done
            goto: climb
        req: [REQ01-09]
      climb:
        do: climb_step()
        transitions:
          - when: done
            goto: find_t
        req: [REQ01-09]
      find_t:
        do: line_trace(edge=left, profile=on_board)
        transitions:
          - when: t_junction(length=10 mm)
            if: distance >= 150 mm
            goto: back
            effect: [stop()]
          - when: distance >= 260 mm
            goto: back
            effect: [stop()]
        req: [REQ01-10]
      back:
        entry: [reanchor(course_distance=13118 mm)]
        do: drive(steer=0 deg, left=-30 %, right=-30 %, distance=back)
        transitions:
          - when: done
            goto: turn
        req: [REQ01-11]
      turn:
        do: drive(steer=55 deg, left=80 %, right=0 %, distance=50 mm)
        transitions:
          - when: done
            goto: reacquire
        req: [REQ01-12]
      reacquire:
        do: circle_turn(angle=66 deg, radius=290 mm, speed=30 %)
        transitions:
          - when: done
            goto: descend
        req: [REQ01-12]
      descend:
        entry: [reanchor(course_distance=13550 mm)]
        do: line_trace(edge=left, profile=on_board)
        transitions:
          - when: course_distance >= 13590 mm
            goto: step_down
        req: [REQ01-13]
      step_down:
        do: straight(distance=250 mm, speed=30 %)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-13]
      finish: final
  shinkansen:
    params:
      wait_after: 1 s
    req: [REQ01-18, REQ01-19]
    initial: curve
    states:
      curve:
        do: circle_turn(angle=-120 deg, radius=200 mm, speed=40 %)
        transitions:
          - when: line_found and distance >= 250 mm
            goto: approach
          - when: done
            goto: approach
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
      cross_1:
        do: straight(distance=300 mm, speed=60 %)
        transitions:
          - when: done
            goto: platform
        req: [REQ01-18]
      platform:
        do: line_trace(edge=right, profile=on_board)
        transitions:
          - when: course_distance >= 14850 mm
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
      cross_2:
        do: straight(distance=650 mm, speed=60 %)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-18]
      finish: final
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
          - when: right_encoder >= 430 deg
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
          - when: right_encoder >= 430 deg
            goto: parked
        req: [REQ01-21]
      parked:
        do: wait(time=1500 ms)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-21]
      finish: final
