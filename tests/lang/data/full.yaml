# A strategy that uses every feature of the language (tests/lang: both syntaxes).
strategy: full_demo
robot: nxtrike
course: R
target: 45 s
req: [REQ02, REQ05-1]
params:
  back_up:
    value: 15mm
    range: [0 mm, 40 mm]
    doc: "REQ01-11: 15 mm best of 0/15/30"
    req: [REQ01-11]
  speed: 50 %
  gain:
    value: 0.8
    doc: proportional gain
  swing:
    value: -30 deg
    range: [-60 deg, 0 deg]
  rate: 120 mm/s
  turn_rate: 1.5 rad/s
calibration:
  black: 591                   # a raw light value
  white: sample
  threshold: 50 %
  req: [REQ03-01, REQ03-02]
profiles:
  straight:
    controller: advanced_pid(kp=gain, ki=0.0, kd=0.5, max=100 %, high=100 %, low=84 %)
    req: [REQ03-06]
  curve: pid(0.6, 0.0, 0.1)
plan:
  - section: first_straight
    do: line_trace(edge=left, profile=straight, speed=speed)
    until: course_distance >= 3.9 m or elapsed > 20 s
    budget: 20 s
    req: [REQ02-01]
  - section: read
    do: read_barcode() -> layout
    until: done
  - section: open_end
    do: line_trace(edge=right, profile=curve)
  - run: figure_l(back=back_up, 2)
    as: figure_l
    budget: 30 s
    req: [REQ02-04]
  - run: route_run
  - run: escape_only
    as: escape_run
machines:
  figure_l:
    params: {back: 15 mm, swing: 60 deg}
    req: [REQ01-09]
    initial: approach
    transitions:
      - when: wheel_stall(for=2 s)
        goto: escape
        req: REQ04-01
      - when: sonar < 30 cm and not line_lost
        goto: escape
        effect:
          - stop()
          - beep(freq=440, duration=100 ms)
    states:
      approach:
        entry: ["stop()", "reanchor(course_distance=3900 mm)"]
        do: line_trace(edge=left, speed=50 %)
        exit: stop()
        transitions:
          - when: wheel_stall(for=200 ms)
            goto: climb
          - when: t_junction
            if: distance > 100 mm
            goto: back
            effect: [stop()]
            req: [REQ01-10]
          - when: distance >= 300 mm and (heading <= -5 deg or heading >= 5 deg)
            goto: approach
          - when: left_encoder - right_encoder != 0 and elapsed * 2 < 10 s / 2
            goto: approach
          - when: line_found == true
            goto: approach
        timeout: {after: 8 s, goto: escape}
        req: [REQ01-09]
      climb:
        do: climb_step()
        transitions: [{when: done, goto: back}]
      back:
        do: drive(steer=0 deg, left=-30 %, right=-30 %, distance=-back)
        transitions: [{when: done, goto: ret}]
      ret:
        do: line_return(swing=swing)   # a sub-machine
        transitions: [{when: done, goto: plan_it}]
      plan_it:
        do: plan_route(layout=layout) -> route
        transitions: [{when: done, goto: finish}]
      idle: {}
      escape:
        do: escape()
        transitions: [{when: done, goto: finish}]
      finish:
        final: true
        req: [REQ01-12]
      aborted: final
  line_return:
    params: {swing: 60 deg}
    initial: turn
    states:
      turn:
        do: turn(angle=swing, power=40 %)
        transitions: [{when: done, goto: found}]
      found: final
  route_run:
    initial: follow
    states:
      follow:
        do: 'follow_route(route=route, label="R #1 \"quoted\"")'
        transitions: [{when: done, goto: done_state}]
      done_state: final
  escape_only:
    initial: go
    states:
      go:
        do: straight(distance=100 mm, power=30 %)
        transitions: [{when: done, goto: stop_here}]
      stop_here: final
