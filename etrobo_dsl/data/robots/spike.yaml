# A SPIKE Prime two-wheel robot of the "HackSPi" kind, the robot the physical classes
# run since 2022 (RasPike-ART: the hub on SPIKE-RT firmware, a Raspberry Pi running the
# program). Two driven wheels on SPIKE large angular motors, a free caster, colour,
# ultrasonic and force sensors, the hub's IMU. Sources are named per number and listed
# in docs/robots.md; "assumption" marks values nobody published: measure yours.
name: spike
doc: SPIKE Prime two-wheel differential drive (large angular motors, caster), colour, ultrasonic and force sensors, hub IMU; RasPike-ART 10 ms cycle.
drive: differential          # two driven wheels and a caster: turns by wheel speeds, spins on the spot
period_ms: 10                # RasPike-ART README (ETrobocon/RasPike-ART): 10 ms cycle
geometry:
  wheel_diameter_mm: 56      # assumption: the SPIKE Prime set's 56 mm wheel; measure yours
  tread_mm: 120              # assumption: wheel centre to wheel centre
  caster_mm: -90             # assumption: the caster 90 mm behind the wheel axle (+ = ahead)
  light_ahead_mm: 70         # assumption: colour sensor 70 mm ahead of the wheel axle centre
  sonar_ahead_mm: 90         # assumption: ultrasonic sensor 90 mm ahead of the axle, facing forward
  mass_kg: 0.8               # assumption
limits:
  power_limit_pct: 100       # SPIKE-RT pup_motor_set_power: -100..100 %
motor:
  model: spike_large_angular # SPIKE large angular motor (LEGO 45602)
  no_load_rpm: 166.7         # Pybricks servo settings (pybricks-micropython lib/pbio/src/servo_settings.c): max rate 1000 deg/s = 166.7 rpm
  nominal_v: 7.3             # LEGO hub battery: 7.3 V nominal
  time_constant_s: 0.05      # assumption: first-order response of a loaded large angular motor
  encoder_counts_per_deg: 1  # SPIKE-RT pup_motor_get_count / Pybricks Motor.angle(): degrees
battery:
  new_v: 8.3                 # assumption: two Li-ion cells full
  worn_v: 7.0                # assumption
light:
  # SPIKE colour sensor, reflection 0..100 % (SPIKE-RT pup_color_sensor_reflection;
  # Pybricks ColorSensor.reflection()): LIGHTER = LARGER. The runtime normalises with
  # the calibration samples; these are the simulator's and the uncalibrated defaults.
  unit: percent
  black_raw: 8               # assumption: reflection over the black line
  white_raw: 80              # assumption: reflection over the white mat
  spot_mm: 6                 # assumption
  noise_raw: 0.7             # assumption
sonar:
  # SPIKE ultrasonic sensor: millimetres, 2000 mm when it measured nothing (Pybricks
  # API: UltrasonicSensor.distance). The device port speaks whole cm, 255 = nothing:
  # an adapter maps 2000 mm to 255 and divides the rest by 10.
  unit: mm
  nothing_mm: 2000
  max_cm: 200                # echoes beyond 2000 mm read as nothing
  period_ms: 40              # assumption: as the EV3 class (teams poll every 40-150 ms)
  cone_deg: 15               # assumption: half-angle of the beam
touch:
  kind: force_sensor         # SPIKE force sensor, read as pressed / not pressed
gyro:
  kind: hub_imu              # the hub's IMU yaw rate
sensors: [light, encoders, sonar, gyro, battery, touch]
sim:                         # simulator model (etrobo_dsl/sim/differential.py); every value here is an assumption
  wheel_width_mm: 14         # tyre width: a wheel stays on a board while its patch overlaps it
  body_rear_mm: 110          # footprint from 110 mm behind the wheel axle (past the caster) ...
  body_front_mm: 110         # ... to 110 mm ahead of it (the sensor bar)
  body_width_mm: 150         # footprint width (tread + tyres)
  traction_accel_mm_s2: 6300 # traction limit: mu 0.8 x g x 80 % of the weight on the driven wheels
  yaw_radius_mm: 70          # radius of gyration for yaw about the axle centre
  surge_power_pct: 80        # step model: the caster gets onto a step only after the mean power
  surge_from_pct: 50         #   rose from below 50 % to at least 80 % within the last 0.3 s (80: a
                             #   full pack runs at 7.3/8.3 of the power asked, battery compensation)
  surge_window_s: 0.3
  rear_climb_pct: 60         # a driven wheel climbs when its power is >= 60 % while pushed
  rear_push_s: 0.1           #   against the edge for 0.1 s
  gyro_noise_dps: 0.3        # yaw-rate noise (std-dev)
  sonar_noise_cm: 0.5        # sonar jitter (std-dev) before rounding to whole cm
  still_mm_s: 5              # below this speed the robot counts as stopped (parking)
devices:
  raspike_art:
    period_ms: 10
    # etrobo-python turns the motor on hub port B the other way round itself (its 2025
    # build instructions); list roles under `reversed:` to make others ReversedMotor
    ports:                   # assumption: a common HackSPi wiring (hub ports A-F); match yours
      left_motor: E
      right_motor: B
      arm_motor: A
      light: C
      touch: D
      sonar: F
