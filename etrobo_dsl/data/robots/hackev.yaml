# The official simulator's robot (the Entry class, ETrobocon/etrobo): an EV3-style
# two-wheel robot, two large motors on ports B and C driving the wheels, an arm motor on
# A, colour, ultrasonic, gyro and touch sensors on ports 1-4, a caster. Sources are named
# per number and listed in docs/robots.md; "assumption" marks values nobody published.
name: hackev
doc: The official simulator's EV3-style two-wheel robot (motors B/C, arm A, sensors on ports 1-4), differential drive with a caster.
drive: differential
period_ms: 10                # etrobo-python dispatch(interval=0.01): the simulator's usual 10 ms cycle
geometry:
  wheel_diameter_mm: 100     # assumption: measure the simulator robot's wheel
  tread_mm: 140              # assumption
  caster_mm: -100            # assumption: caster 100 mm behind the wheel axle (+ = ahead)
  light_ahead_mm: 80         # assumption: colour sensor ahead of the axle centre
  sonar_ahead_mm: 100        # assumption
  mass_kg: 1.0               # assumption
limits:
  power_limit_pct: 100       # simulator protocol: motor power -100..100
motor:
  model: ev3_large           # EV3 large motor
  no_load_rpm: 170           # LEGO Education EV3 large motor: 160-170 rpm
  nominal_v: 7.4             # assumption: EV3 rechargeable pack nominal voltage
  time_constant_s: 0.06      # assumption
  stall_torque_nm: 0.4       # LEGO Education EV3 large motor: stall torque 40 N.cm
  encoder_counts_per_deg: 1  # EV3 tacho / simulator motor count: degrees
battery:
  new_v: 8.3                 # assumption
  worn_v: 7.0                # assumption
light:
  unit: percent              # simulator "reflected" value 0..100, LIGHTER = LARGER
  black_raw: 5               # assumption
  white_raw: 70              # assumption
  spot_mm: 6                 # assumption
  noise_raw: 0.5             # assumption
sonar:
  unit: cm                   # simulator sonar distance in cm
  period_ms: 40              # assumption
  max_cm: 255                # assumption: 255 = nothing, as the EV3 ultrasonic sensor
  cone_deg: 15               # assumption
sensors: [light, encoders, sonar, gyro, battery, touch]
sim:                         # simulator model; every value here is an assumption
  wheel_width_mm: 20
  body_rear_mm: 120
  body_front_mm: 120
  body_width_mm: 170
  traction_accel_mm_s2: 6300
  yaw_radius_mm: 80
  surge_power_pct: 80        # below 90: a full pack runs at 7.4/8.3 of the power asked (battery compensation)
  surge_from_pct: 50
  surge_window_s: 0.3
  rear_climb_pct: 60
  rear_push_s: 0.1
  gyro_noise_dps: 0.3
  sonar_noise_cm: 0.5
  still_mm_s: 5
devices:
  # The official simulator's port map (ETrobocon/etrobo; etrobo-python's simulator
  # backend maps motor slots B -> 0, C -> 1 with C reversed, A -> 2).
  simulator:
    period_ms: 10
    ports:
      right_motor: B         # assumption: as the etrobo sample programs wire it (B right, C left)
      left_motor: C
      arm_motor: A
      touch: "1"
      light: "2"
      sonar: "3"
      gyro: "4"
  ev3dev:                    # the same robot built with EV3 parts under ev3dev
    period_ms: 10
    ports:
      left_motor: outC
      right_motor: outB
      steer_motor: null      # no steering motor: a differential drive
      touch: in1
      light: in2
      sonar: in3
      gyro: in4
