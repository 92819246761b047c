# NXTrike, the ET Robocon 2014-2015 Advanced-class robot.
# Numbers from shared FACTS.md; "assumption" marks values nobody published.
name: nxtrike
doc: Two rear NXT drive motors, worm-gear steered front wheel, NXT light and ultrasonic sensors.
period_ms: 4                 # nxtOSEK 4 ms tasks
geometry:
  wheel_diameter_mm: 81.6    # FACTS: rear wheel 81.6 mm
  tread_mm: 150              # assumption (unpublished)
  wheelbase_mm: 170          # assumption (unpublished)
  sensor_offset_mm: 60       # assumption: light sensor ahead of the front axle
  sonar_offset_mm: 80        # assumption: sonar ahead of the rear axle centre... front of robot
  mass_kg: 0.9               # assumption
limits:
  steer_limit_deg: 80        # organisers' NXTrike library: +-80 deg
  power_limit_pct: 100
motor:
  no_load_rpm: 170           # FACTS: ~170 rpm no-load at 9 V and PWM 100
  nominal_v: 9.0
  time_constant_s: 0.06      # assumption: first-order response of a loaded NXT motor
  stall_torque_nm: 0.5       # FACTS: stall ~0.5 N.m
  encoder_counts_per_deg: 1
steering:
  counts_per_deg: 8          # FACTS: 8 encoder counts per steering degree
  p_gain: 3.0                # FACTS: PWM = clamp(3 x error, 30..75)
  pwm_min: 30
  pwm_max: 75
  max_rate_deg_s: 240        # assumption: steering slew at PWM 75 through the worm gear
  diff_outer: 0.00012        # FACTS: electronic differential outer x (1 + 0.00012 th^2)
  diff_inner: 0.00032        # FACTS: inner / (1 + 0.00032 th^2)
battery:
  new_v: 9.0
  worn_v: 7.2
light:
  black_raw: 591             # FACTS: sample program black 591 / white 542
  white_raw: 542
  spot_mm: 8                 # assumption: sensor spot diameter
  noise_raw: 1.5             # assumption: std-dev of raw noise
sonar:
  period_ms: 40              # FACTS: teams polled every 40-150 ms (>= 15 ms)
  max_cm: 255
  cone_deg: 15               # assumption: half-angle of the beam
sensors: [light, encoders, steering, sonar, gyro, battery, touch]
