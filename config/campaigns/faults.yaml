# Fault handling in numbers: the default campaign's dispersed truth, one injected fault per
# run drawn over kind, unit and start time (src/adcs_campaign/faults.py).
#   adcs_campaign run --spec config/campaigns/faults.yaml --runs 300 --out runs/faults
# The fault goes to the truth only; the flight software keeps its nominal view and finds it.
name: faults
description: >-
  Default mission with the truth dispersed as in default.yaml and one hardware fault per run
  (jet stuck open or closed, wheel failed, star-tracker blackout, gyro bias step, a wheel
  failure with a bias step) on a random unit, starting in pointing between 3000 and 7500 s.
seed: 20241225
confidence: 0.9
mission:
  # the latest start (7500 s) plus one orbit (5677 s) for the recovery to show
  duration_s: 13200
  actuators: wheels_and_jets
  estimator: mekf
dispersions_from: default.yaml
faults:
  kinds: [jet_stuck_on, jet_stuck_off, wheel_failed, star_tracker_blackout, gyro_bias_step,
          wheel_failed+gyro_bias_step]
  start_s: {low: 3000, high: 7500}
  blackout_duration_s: 300       # [s]
  bias_step_deg_s: 0.05          # [deg/s] |step|, random axis (18 times the 3-sigma turn-on bias)
# Per fault kind (METRIC@KIND): over every run that injected it.
requirements:
  # A jet stuck open: found, isolated (the latch valve closed) within 2 s in every run, and
  # the Sun held within 1 deg within one orbit (SAFE).
  fault_detected@jet_stuck_on: {min: ">= 1"}
  fault_isolated@jet_stuck_on: {min: ">= 1"}
  fault_latency_s@jet_stuck_on: {max: "< 2"}
  fault_restored_within_orbit@jet_stuck_on: {min: ">= 1"}
  # A failed wheel, alone or with a gyro bias step: declared within 5 s, the pointing back
  # below 1 deg within one orbit on the three others.
  fault_detected@wheel_failed: {min: ">= 1"}
  fault_isolated@wheel_failed: {min: ">= 1"}
  fault_latency_s@wheel_failed: {max: "< 5"}
  fault_restored_within_orbit@wheel_failed: {min: ">= 1"}
  fault_detected@wheel_failed+gyro_bias_step: {min: ">= 1"}
  fault_isolated@wheel_failed+gyro_bias_step: {min: ">= 1"}
  fault_latency_s@wheel_failed+gyro_bias_step: {max: "< 5"}
  fault_restored_within_orbit@wheel_failed+gyro_bias_step: {min: ">= 1"}
  # Nothing is isolated that was not injected.
  fault_wrong_isolations: {max: "< 1"}
  # The blackout and the bias step: the pointing recovers within one orbit.
  fault_restored_within_orbit@star_tracker_blackout: {min: ">= 1"}
  fault_restored_within_orbit@gyro_bias_step: {min: ">= 1"}
