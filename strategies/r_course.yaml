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
calibration:
  black: sample
  white: sample
  threshold: 50 %
  req: [REQ03-01, REQ03-02, REQ03-03, REQ03-04]
profiles:
  straight:
    controller: advanced_pid(kp=0.6, ki=0.02, kd=0, max=100 %, high=100 %, low=84 %)
    req: [REQ03-06, REQ03-07, REQ02-05]
  curve:
    controller: advanced_pid(kp=1.4, ki=0.05, kd=0.4, max=80 %, high=80 %, low=32 %)
    req: [REQ03-06, REQ03-07, REQ02-05]
  sharp:
    controller: advanced_pid(kp=1.8, ki=0.1, kd=0.8, max=65 %, high=65 %, low=26 %)
    req: [REQ03-06, REQ03-07, REQ02-05]
  board:
    controller: pid(kp=1.2, ki=0, kd=0.3, speed=40 %)
    req: [REQ03-06]
plan:
  - section: start_straight
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 3900 mm
    req: [REQ02-01, REQ02-05]
  - section: curve_1
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 4600 mm
    req: [REQ02-01, REQ02-05]
  - section: straight_2
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 5400 mm
    req: [REQ02-01, REQ02-05]
  - section: curve_2
    do: line_trace(edge=left, profile=sharp)
    until: course_distance >= 6450 mm
    req: [REQ02-01, REQ02-05]
  - section: to_gate_r
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 7450 mm
    budget: 20 s
    req: [REQ02-01, REQ02-05]
  - run: u_turn()
    as: turn_back
    req: [REQ02-02]
  - section: return_straight
    do: line_trace(edge=right, profile=straight)
    until: course_distance >= 11600 mm
    req: [REQ02-03, REQ02-05]
  - section: to_goal
    do: line_trace(edge=right, profile=curve)
    until: course_distance >= 12300 mm
    budget: 20 s
    req: [REQ02-03, REQ02-05]
  - section: to_figure_l
    do: line_trace(edge=left, profile=board)
    until: course_distance >= 12800 mm
    req: [REQ02-04, REQ02-05]
  - run: figure_l(back=back_up)
    as: figure_l
    budget: 30 s
    req: [REQ02-04]
  - run: shinkansen(wait_after=train_wait)
    as: shinkansen
    req: [REQ01-18, REQ01-19]
  - run: parallel_parking()
    as: parallel_parking
    req: [REQ01-20, REQ01-21]
machines:
  u_turn:
    req: [REQ02-02]
    initial: swing
    states:
      swing:
        do: drive(steer=80 deg, left=60 %, right=10 %)
        transitions:
          - when: heading >= 170 deg
            goto: find
      find:
        do: search_line(swing=60 deg, first=right)
        transitions:
          - when: done
            goto: finish
      finish: final
  figure_l:
    params:
      back: 15 mm
    req: [REQ01-09, REQ01-10, REQ01-11, REQ01-12, REQ01-13]
    initial: approach
    states:
      approach:
        do: line_trace(edge=left, profile=board)
        transitions:
          - when: wheel_stall(for=200 ms)
            goto: climb
        timeout:
          after: 10 s
          goto: climb
        req: [REQ01-09]
      climb:
        do: climb_step()
        transitions:
          - when: done
            goto: find_t
        req: [REQ01-09]
      find_t:
        do: line_trace(edge=right, profile=board)
        transitions:
          - when: t_junction
            goto: back
            effect: [stop()]
          - when: distance >= 600 mm
            goto: back
            effect: [stop()]
        req: [REQ01-10]
      back:
        do: drive(steer=0 deg, left=-30 %, right=-30 %, distance=back)
        transitions:
          - when: done
            goto: turn
        req: [REQ01-11]
      turn:
        do: drive(steer=55 deg, left=80 %, right=0 %, distance=50 mm)
        transitions:
          - when: done
            goto: descend
        req: [REQ01-12]
      descend:
        do: line_trace(edge=left, profile=board)
        transitions:
          - when: distance >= 400 mm
            goto: finish
        req: [REQ01-13]
      finish: final
  shinkansen:
    params:
      wait_after: 1 s
      platform: 250 mm
    req: [REQ01-18, REQ01-19]
    initial: approach
    states:
      approach:
        do: line_trace(edge=left, profile=board)
        transitions:
          - when: distance >= 300 mm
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
        do: straight(distance=250 mm, speed=70 %)
        transitions:
          - when: done
            goto: platform
        req: [REQ01-18]
      platform:
        do: line_trace(edge=left, profile=board)
        transitions:
          - when: distance >= platform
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
        do: straight(distance=250 mm, speed=70 %)
        transitions:
          - when: done
            goto: finish
        req: [REQ01-18]
      finish: final
  parallel_parking:
    req: [REQ01-20, REQ01-21]
    initial: approach
    states:
      approach:
        do: line_trace(edge=left, profile=board)
        transitions:
          - when: distance >= 500 mm
            goto: turn_in
            effect: [stop()]
        req: [REQ01-20]
      turn_in:
        do: drive(steer=67 deg, left=60 %, right=13 %)
        transitions:
          - when: left_encoder >= 455 deg and right_encoder >= 100 deg
            goto: back
        req: [REQ01-21]
      back:
        do: straight(distance=-49 mm, speed=30 %)
        transitions:
          - when: done
            goto: turn_out
        req: [REQ01-21]
      turn_out:
        do: drive(steer=67 deg, left=60 %, right=13 %)
        transitions:
          - when: left_encoder >= 455 deg and right_encoder >= 100 deg
            goto: parked
        req: [REQ01-21]
      parked:
        do: stop()
        transitions:
          - when: done
            goto: finish
        req: [REQ01-21]
      finish: final
