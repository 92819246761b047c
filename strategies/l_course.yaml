# Generated from l_course.etr by `etrobo-dsl convert --to yaml`: the same strategy
# (equal IR). The reasons behind the numbers are the comments in l_course.etr.
strategy: seed_l_course
robot: nxtrike
course: L
target: 80 s
req: [REQ02, REQ03-05]
params:
  bridge_trace:
    value: 600 mm
    range: [100 mm, 1500 mm]
    doc: trace on the bridge (REQ01-02)
    req: [REQ01-02]
  swing:
    value: 60 deg
    range: [10 deg, 80 deg]
    doc: line-return swing width
    req: [REQ01-04, REQ01-08]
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
  - section: start_straight
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 3000 mm
    req: [REQ02-06, REQ02-09]
  - section: curve_1
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 4500 mm
    req: [REQ02-06, REQ02-09]
  - section: to_bridge
    do: line_trace(edge=left, profile=sharp)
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
  - section: rejoin
    do: line_trace(edge=left, profile=gentle)
    until: distance >= 500 mm
    req: [REQ02-08, REQ02-09]
  - section: to_goal
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 10350 mm
    budget: 15 s
    req: [REQ02-08, REQ02-09]
  - run: right_angle_parking(depth=park_depth)
    as: right_angle_parking
    req: [REQ01-20, REQ01-21]
machines:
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
        timeout:
          after: 6 s
          goto: lost
      found: final
      lost: final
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
        timeout:
          after: 10 s
          goto: square
        req: [REQ01-01]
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
      step_down:
        do: straight(distance=230 mm, speed=30 %)
        transitions:
          - when: done
            goto: align
        req: [REQ01-03]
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
  area_2:
    req: [REQ01-05, REQ01-06, REQ01-07, REQ01-08]
    initial: to_curve
    states:
      to_curve:
        do: line_trace(edge=right, profile=tight)
        transitions:
          - when: course_distance >= 6450 mm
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
      square:
        entry: [reanchor(course_distance=6564 mm)]
        do: drive(steer=0 deg, left=0 %, right=0 %, time=300 ms)
        transitions:
          - when: done
            goto: climb
        req: [REQ01-05]
      climb:
        do: climb_step()
        transitions:
          - when: done
            goto: read
        req: [REQ01-05]
      read:
        do: read_barcode(lead=20 mm) -> layout
        transitions:
          - when: done
            goto: plan
        req: [REQ01-05]
      plan:
        do: plan_route(layout=layout) -> route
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
  obstacle_run:
    req: [REQ01-07]
    initial: follow
    transitions:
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
  right_angle_parking:
    params:
      depth: 470 mm
    req: [REQ01-20, REQ01-21]
    initial: approach
    states:
      approach:
        do: line_trace(edge=left, profile=tight)
        transitions:
          - when: heading <= -85 deg
            goto: to_space
            effect: [reanchor(course_distance=11690 mm)]
        req: [REQ01-20]
      to_space:
        do: line_trace(edge=left, profile=slow)
        transitions:
          - when: course_distance >= 11960 mm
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
