# Control laws and mode machine of the flight software (report section 9, docs/model.md "Control").
# Loaded by adcs::loadControlParams (detumble, pointing) and adcs::loadModeParams (modes).
control:
  detumble:
    # Phase 1 gain scale [N m s]: k_w1 = coarse_gain_nms * coarse_axis_weights (report eq. 34).
    coarse_gain_nms: 0.8
    # Phase 1 per-axis weights [-] (report eq. 34: [1, 1/4, 1/16]).
    coarse_axis_weights: [1.0, 0.25, 0.0625]
    # Phase 1 torque is zero while |w_gyro| is below this [rad/s] (report section 9.1).
    coarse_cutoff_rad_s: 0.02
    # Phase 2 gain scale [N m s]: k_w2 = fine_gain_nms * fine_axis_weights (report eq. 36).
    fine_gain_nms: 0.6
    # Phase 2 per-axis weights [-] (report eq. 36: [1/2, 1/2, 1]).
    fine_axis_weights: [0.5, 0.5, 1.0]
    # Phase 2 (and SAFE rate hold) torque is zero while |w_est| is below this [rad/s]
    # (report section 9.1).
    fine_cutoff_rad_s: 0.0007
  pointing:
    # Pointing/slew PD law (report eq. 38). Each gain and bound below is multiplied by
    # [Ix/Iz, Iy/Iz, 1] computed from the spacecraft inertia.
    jets:
      # Proportional gain scale with jets only [N m / rad] (report section 9.3).
      kp_nm: 0.016
      # Derivative gain scale with jets only [N m s / rad] (report section 9.3).
      kd_nms: 0.072
      # Per-axis torque bound scale with jets only [N m] (report section 9.3: +-1e-2).
      max_torque_nm: 1.0e-2
    wheels:
      # Proportional gain scale when the wheels point (wheels_and_jets) [N m / rad]
      # (report section 9.3).
      kp_nm: 0.0016
      # Derivative gain scale when the wheels point [N m s / rad] (report section 9.3).
      kd_nms: 0.0072
      # Per-axis torque bound scale when the wheels point [N m] (report section 9.3: +-1e-3).
      max_torque_nm: 1.0e-3
    # T_c is zeroed when |T_c| is below this [N m] (report section 9.3, docs/model.md "Control").
    dead_zone_nm: 1.0e-6
  modes:
    # Time spent in DETUMBLE_COARSE before DETUMBLE_FINE [s] (report section 9.1).
    detumble_coarse_duration_s: 2500.0
    # Time spent in DETUMBLE_FINE before SLEW [s] (report section 9.1).
    detumble_fine_duration_s: 60.0
    # SLEW is done when the error angle stays below this [deg] (docs/model.md "Control").
    slew_done_deg: 2.0
    # ... continuously for this long [s] (docs/model.md "Control").
    slew_settle_s: 20.0
    # A commanded SLEW from DETUMBLE_* or SAFE needs |w| below this [deg/s]; also the rate
    # above which a restarted mode manager resumes in DETUMBLE_COARSE (report 9.1: 1 deg/s
    # is the end of coarse detumbling).
    slew_max_rate_deg_s: 1.0
    # Desaturate when max_i |h_i| / h_max exceeds this [-] (docs/model.md "Actuators": 80 %).
    desaturation_momentum_fraction: 0.8
    # ... once Sun or Earth pointing has lasted this long [s] (beyond the report), so the
    # slew or a SUN <-> EARTH re-pointing has settled. Measured (adcs_sim, seed 1): the error
    # is below 0.1 deg 70 s after the slew ends and 143 s after the 110 deg switch to Earth
    # pointing at 4617 s.
    desaturation_momentum_settle_s: 200.0
    # A desaturation (at each pericenter crossing, on high momentum or on command) lasts until
    # no one-tick jet pulse would reduce the stored momentum |A h| further, or this long at
    # most [s] (docs/model.md "Actuators"). The jets give only +-1.53e-5 N m of pure x torque
    # (pairs 1+3, 2+4): dumping 0.016 N m s stored in one wheel takes 677 s (test_allocation).
    desaturation_max_duration_s: 1200.0
    # SLEW, pointing or DESATURATION go to SAFE when the estimator reports no valid attitude
    # for longer than this [s] (beyond the report).
    attitude_loss_timeout_s: 60.0
