# Tutorial 2 in YAML: the same strategy as 02_sections.etr (equal IR), written by
#   etrobo-dsl convert examples/02_sections.etr --to yaml
strategy: oval_sections
robot: nxtrike
course: oval
target: 20 s
params:
  curve_kp:
    value: 1.2
    range: [0.6, 2.4]
    doc: steering gain on the curves
  curve_power:
    value: 80 %
    range: [50 %, 100 %]
    doc: base power on the curves
calibration:
  black: sample
  white: sample
  threshold: 50 %
profiles:
  straight: advanced_pid(kp=0.6, ki=0, kd=0.05, max=100 %, high=100 %, low=84 %)
  curve: advanced_pid(kp=curve_kp, ki=0, kd=0.1, max=curve_power, high=curve_power, low=32 %)
plan:
  - section: straight_1
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 900 mm
  - section: curve_1
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 2900 mm
    budget: 8 s
  - section: straight_2
    do: line_trace(edge=left, profile=straight)
    until: course_distance >= 3900 mm
  - section: curve_2
    do: line_trace(edge=left, profile=curve)
    until: course_distance >= 6100 mm
    budget: 8 s
