# The seed team's requirements (USDM), translated from the seed design model
# (the seed's design model, docs/facts.md).
# Ids and numbers are the seed's. REQ01-14 .. REQ01-17 are missing from the seed's
# OCR text and are therefore not listed (docs/facts.md: 01-14 to 01-17 are missing from its scanned text).
# Goal: result time -30 s (run time - bonus, summed over the L and R courses).
requirements:
  - id: REQ01
    text: Conquer all six difficult sections
    reason: To earn the bonus time of 155 s in total set on the six difficult sections
    explanation: Realise the control strategy devised for each difficult section and conquer each of them
    groups:
      - name: Conquer the double bridge
        specs:
          - id: REQ01-01
            text: >-
              Judge arrival at the double bridge from the rear wheels stopping against
              the step, lift the front wheel and climb onto the bridge
          - id: REQ01-02
            text: After climbing onto the bridge, line-trace a fixed distance on it
          - id: REQ01-03
            text: After stepping down, back up to align the rear wheels with the edge of the bridge
          - id: REQ01-04
            text: >-
              After backing up, if the line has been lost, search for the line and
              return onto it
      - name: Conquer the unspecified area II
        specs:
          - id: REQ01-05
            text: Read the barcode to learn the layout of the obstacles
          - id: REQ01-06
            text: Decide the route according to the obstacle layout learnt
          - id: REQ01-07
            text: Drive the decided route by combining straight runs and turns
          - id: REQ01-08
            text: After conquering the obstacle area, search for the line and return onto it
      - name: Conquer Figure L
        specs:
          - id: REQ01-09
            text: >-
              Judge arrival at Figure L by touching the step with the front wheel, lift
              the front wheel and climb on the right side of the line
          - id: REQ01-10
            text: After climbing, line-trace, detect the T-junction and stop
          - id: REQ01-11
            text: >-
              After detecting the T-junction, back up a fixed distance so that no wheel
              drops off the edge of the board
          - id: REQ01-12
            text: After backing up, turn right 55 deg
          - id: REQ01-13
            text: After turning right, line-trace and step down
      - name: Conquer the Shinkansen
        specs:
          - id: REQ01-18
            text: After the train has passed, cross the track without touching the train
          - id: REQ01-19
            text: >-
              After crossing the first track, line-trace on the platform and stop at the
              train detection position
      - name: Conquer the parking
        specs:
          - id: REQ01-20
            text: Know the running position and decide where the parking manoeuvre starts
          - id: REQ01-21
            text: After reaching the start position of the parking manoeuvre, park at the target position
  - id: REQ02
    text: Run the R course in 45 s and the L course in 80 s
    reason: >-
      Together with the 155 s bonus of the six difficult sections, this achieves the
      result time of -30 s (45 + 80 - 155)
    explanation: >-
      Set a target time for each section, taking into account the time the difficult
      sections and the turn-back take
    groups:
      - name: Run the R course within 45 s
        specs:
          - id: REQ02-01
            text: Line-trace and pass the first goal gate R within 20 s of the start
          - id: REQ02-02
            text: After passing the first goal gate R, turn back
          - id: REQ02-03
            text: Line-trace and pass the goal gate within 20 s of turning back
          - id: REQ02-04
            # the seed's OCR garbles this line; we read it (interpreted, docs/facts.md) as 30 s to Figure L
            text: After passing the goal gate, reach Figure L within 30 s
          - id: REQ02-05
            text: >-
              Manage the R course divided into sections and switch the running strategy
              according to the section being run
      - name: Run the L course within 80 s
        specs:
          - id: REQ02-06
            text: Line-trace and reach the double bridge within 15 s of the start
          - id: REQ02-07
            text: Conquer the unspecified area II within 50 s from the double bridge of the L course
          - id: REQ02-08
            text: After conquering the unspecified area II, pass the goal gate within 15 s
          - id: REQ02-09
            text: >-
              Manage the L course divided into sections and switch the running strategy
              according to the section being run
  - id: REQ03
    text: Keep the run stable from start to goal
    reason: >-
      If an unstable run leaves the course, the result time of -30 s cannot be
      achieved
    explanation: >-
      Line-trace with a stable drive that depends neither on the environment nor on the
      battery level, for a high completion rate
    groups:
      - name: Calibrate
        specs:
          - id: REQ03-01
            text: Obtain the light sensor value on the black part (the line)
          - id: REQ03-02
            text: Obtain the light sensor value on the white part of the course
      - name: Run independently of the environment
        specs:
          - id: REQ03-03
            text: Normalise the deviation using the white and black light values obtained
          - id: REQ03-04
            text: Decide the threshold from the normalised light value
      - name: Run independently of the battery
        specs:
          - id: REQ03-05
            text: Decide a motor output that does not depend on the battery level
      - name: Line-trace stably
        specs:
          - id: REQ03-06
            text: >-
              PID-control the rear motor outputs from the deviation between the light
              sensor threshold and the value read
          - id: REQ03-07
            text: Decide the front steering angle from the rear motors' output ratio
