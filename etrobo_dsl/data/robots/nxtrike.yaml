# NXTrike, the ET Robocon 2014-2015 Advanced-class robot.
# Numbers from docs/facts.md; "assumption" marks values nobody published.
name: nxtrike
doc: Two rear NXT drive motors, worm-gear steered front wheel, NXT light and ultrasonic sensors.
drive: steered_trike        # two driven rear wheels, a worm-gear steered front wheel (docs/robots.md)
period_ms: 4                 # nxtOSEK 4 ms tasks
geometry:
  wheel_diameter_mm: 81.6    # docs/facts.md: rear wheel 81.6 mm
  tread_mm: 150              # assumption (unpublished)
  wheelbase_mm: 170          # assumption (unpublished)  # etrobo: narrow[wheelbase_mm] a steered circle's radius is the wheelbase over tan(front angle), so R's circles tighten on a shorter robot: at 153 mm the r 200 curve after Figure L turns past the line and the robot stalls on Figure L's edge; measure yours (docs/robots.md)
  sensor_offset_mm: 60       # assumption: light sensor ahead of the front axle
  sonar_offset_mm: 80        # assumption: sonar ahead of the rear axle centre... front of robot
  mass_kg: 0.9               # assumption
limits:
  steer_limit_deg: 80        # organisers' NXTrike library: +-80 deg
  power_limit_pct: 100
motor:
  no_load_rpm: 170           # docs/facts.md: ~170 rpm no-load at 9 V and PWM 100
  nominal_v: 9.0
  time_constant_s: 0.06      # assumption: first-order response of a loaded NXT motor
  stall_torque_nm: 0.5       # docs/facts.md: stall ~0.5 N.m
  encoder_counts_per_deg: 1
steering:
  counts_per_deg: 8          # docs/facts.md: 8 encoder counts per steering degree
  p_gain: 3.0                # docs/facts.md: PWM = clamp(3 x error, 30..75)
  pwm_min: 30
  pwm_max: 75
  max_rate_deg_s: 240        # assumption: steering slew at PWM 75 through the worm gear
  diff_outer: 0.00012        # docs/facts.md: electronic differential outer x (1 + 0.00012 th^2)
  diff_inner: 0.00032        # docs/facts.md: inner / (1 + 0.00032 th^2)
battery:
  new_v: 9.0
  worn_v: 7.2
light:
  black_raw: 591             # docs/facts.md: sample program black 591 / white 542
  white_raw: 542
  spot_mm: 8                 # assumption: sensor spot diameter
  noise_raw: 1.5             # assumption: std-dev of raw noise
sonar:
  period_ms: 40              # docs/facts.md: teams polled every 40-150 ms (>= 15 ms)
  max_cm: 255
  cone_deg: 15               # assumption: half-angle of the beam
sensors: [light, encoders, steering, sonar, gyro, battery, touch]
sim:                         # simulator model (etrobo_dsl/sim); every value here is an assumption
  wheel_width_mm: 20         # tyre width: a wheel stays on a board while its patch overlaps it
  body_rear_mm: 60           # footprint from 60 mm behind the rear axle ...
  body_front_mm: 250         # ... to 250 mm ahead of it (just past the light sensor)
  body_width_mm: 180         # footprint width (tread + tyres)
  sonar_ahead_mm: 240        # sonar 240 mm ahead of the rear axle, facing forward
  traction_accel_mm_s2: 5500 # traction limit: mu 0.8 x g x 70 % of the weight on the rear wheels
  front_grip_mm_s2: 2350     # front wheel side grip: mu 0.8 x g x 30 % of the weight (docs/facts.md: rearward CoG)
  yaw_radius_mm: 100         # radius of gyration for yaw about the rear axle (mass mostly at the rear)
  surge_power_pct: 90        # step model: the front wheel gets up a step only when the mean rear power
  surge_from_pct: 50         #   rose from below 50 % to at least 90 % within the last 0.3 s
  surge_window_s: 0.3        #   (the seed's "sudden surge" that lifts the front wheel)
  rear_climb_pct: 60         # a rear wheel climbs when its own power is >= 60 % while it has been
  rear_push_s: 0.1           #   pushed against the edge for 0.1 s; below that it stalls (encoders stop)
  gyro_noise_dps: 0.5        # yaw-rate noise (std-dev)
  sonar_noise_cm: 0.5        # sonar jitter (std-dev) before rounding to whole cm
  still_mm_s: 5              # below this speed the robot counts as stopped (parking)
devices:
  nxt:
    # Host-driven over nxt-python: every direct command is a USB/Bluetooth round trip
    # (~30 ms each over Bluetooth, docs/facts.md), so the loop runs far slower than nxtOSEK's
    # 4 ms. A tick takes ~8 direct commands (3 encoders, light, touch, sonar I2C);
    # assumption: 50 ms suits USB; over Bluetooth plan on ~250 ms (--period 250).
    period_ms: 50
    ports:                   # assumption: the usual NXTrike wiring; match yours
      steer_motor: A
      left_motor: B
      right_motor: C
      touch: S1
      sonar: S2
      light: S3
