# An EV3-class trike: the NXTrike layout rebuilt with EV3 parts and run under ev3dev
# (python-ev3dev2 on the brick). "assumption" marks values nobody published: measure
# yours and override them here.
name: ev3
doc: Two rear EV3 large motors, a steered front wheel on a medium motor, EV3 colour, ultrasonic, gyro and touch sensors.
drive: steered_trike        # a steered front wheel (docs/robots.md)
period_ms: 10                # docs/facts.md: EV3/SPIKE class platforms run 5-10 ms control periods
geometry:
  wheel_diameter_mm: 81.6    # assumption: the NXTrike's wheels fit the EV3 large motor hub
  tread_mm: 150              # assumption (as NXTrike)
  wheelbase_mm: 170          # assumption (as NXTrike)
  sensor_offset_mm: 60       # assumption
  sonar_offset_mm: 80        # assumption
  mass_kg: 1.0               # assumption: the EV3 brick is heavier than the NXT
limits:
  steer_limit_deg: 80        # as the NXTrike steering (+-80 deg)
  power_limit_pct: 100
motor:
  no_load_rpm: 170           # assumption: EV3 large motor ~170 rpm loaded at 100 % duty (max_speed 1050 counts/s unloaded)
  nominal_v: 7.4             # assumption: EV3 rechargeable pack nominal voltage
  time_constant_s: 0.06      # assumption
  stall_torque_nm: 0.4       # assumption: EV3 large motor stall torque
  encoder_counts_per_deg: 1  # EV3 tacho: 360 counts per rotation
steering:
  counts_per_deg: 8          # assumption: the same 1:8 worm-gear steering as the NXTrike
  p_gain: 3.0                # docs/facts.md (NXTrike library): PWM = clamp(3 x error, 30..75)
  pwm_min: 30
  pwm_max: 75
  max_rate_deg_s: 180        # assumption: medium motor at 75 % through the 1:8 worm gear
  deadband_deg: 1.0          # assumption: stop the steering motor within 1 deg of the target
  diff_outer: 0.00012        # docs/facts.md: electronic differential (NXTrike library)
  diff_inner: 0.00032
battery:
  new_v: 8.3                 # assumption: EV3 rechargeable pack full
  worn_v: 7.0                # assumption
light:
  # EV3 colour sensor, reflected-light mode: 0..100, LIGHTER = LARGER (the NXT raw
  # value is the other way round). The runtime normalises with the calibration
  # samples, so only these defaults (used when a strategy fixes no calibration and
  # by the simulator) depend on the direction.
  black_raw: 6               # assumption: typical COL-REFLECT over the black line
  white_raw: 62              # assumption: typical COL-REFLECT over the white mat
  spot_mm: 6                 # assumption
  noise_raw: 0.7             # assumption
sonar:
  period_ms: 40              # docs/facts.md: poll no faster than every 15 ms; teams used 40-150 ms
  max_cm: 255
  cone_deg: 15               # assumption
sensors: [light, encoders, steering, sonar, gyro, battery, touch]
devices:
  ev3dev:
    period_ms: 10
    ports:                   # ev3dev port names; null = not fitted
      left_motor: outB
      right_motor: outC
      steer_motor: outA
      touch: in1
      gyro: in2
      light: in3
      sonar: in4
