# Attitude sensors of the 6U CubeSat: STIM300 rate gyro and Terma T1 star tracker
# (report section 5, tables 4-5, eqs. 7-11; docs/model.md "Sensors"). Vectors in BODY axes.
sensors:
  # Rate gyro, w_gyro = w + n + b (report eq. 7): n white with sigma = ARW / sqrt(t_s) per
  # axis, b a random walk b_{k+1} = b_k + RRW sqrt(t_s) eta (docs/model.md "Sensors").
  gyro:
    # [Hz] sample rate 1 / t_s, accepted 1..2000 (STIM300 "up to 2000 Hz", report table 4);
    # default 10 Hz, docs/model.md "Sensors"
    sample_rate_hz: 10.0
    arw_deg_sqrt_h: 0.15  # [deg/sqrt(h)] angle random walk ARW; report table 4
    # [deg/h/sqrt(h)] rate random walk RRW driving the bias (the report's undefined "RRW");
    # docs/model.md "Sensors"
    rrw_deg_h_sqrt_h: 0.3
    initial_bias_deg_h: [1.0, 1.0, 1.0]  # [deg/h] b(0) per BODY axis; report section 5.1
  # Star tracker: random stars in the FOV, exact inertial directions v_N (eq. 10) and noisy
  # body directions s_B (eq. 11); no output while blinded (docs/model.md "Sensors").
  star_tracker:
    rate_hz: 10.0  # [Hz] sample rate, at most 10 Hz (report table 5) and a whole fraction of the control rate
    stars_per_sample: 3  # [-] stars per sample, must be 3; report section 5.2
    # [deg] full cone angle of the circular FOV, alpha_i ~ U[0, fov/2]; report table 5, eq. (9)
    fov_deg: 20.0
    accuracy_deg: 0.0027778  # [deg] 1-sigma error angle per axis of A_err; report table 5, eq. (11)
    # [-] A_B/S, sensor-to-body DCM, row-major; boresight sensor +x = body -y; report eq. (8)
    a_b_s: [0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    # [deg] invalid while the Sun-boresight angle is below this (= FOV half-angle);
    # docs/model.md "Sensors"
    sun_exclusion_half_angle_deg: 10.0
    earth_limb_exclusion: false  # [-] also invalid near the Earth; off, docs/model.md "Sensors"
    # [deg] margin on the Earth's angular radius asin(R/r): invalid while the angle from the
    # boresight to the Earth centre is below asin(R/r) + margin (10 deg = FOV half-angle keeps
    # the limb outside the FOV); project choice
    earth_limb_margin_deg: 10.0
