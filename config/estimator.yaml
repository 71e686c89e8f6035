# Flight-side attitude determination (report section 8, eqs. 32-35; docs/model.md
# "Attitude determination"): Wahba by SVD from the star tracker, gyro propagation in between, and the
# extended state observer (ESO) for the body rate and the disturbance torque.
estimator:
  # [-] attitude determination: mekf (multiplicative EKF with gyro-bias estimation, beyond
  # the report; docs/model.md "Attitude determination") or wahba (the report's Wahba solution
  # per star sample, gyro propagation while blinded)
  type: mekf
  # [1/s] ESO rate gain k_a in w_est_dot = I^-1(-w_est x I w_est + d_est + T_p)
  # + k_a (w_gyro - w_est); report eq. (35), docs/model.md
  k_a_1_s: 0.05
  # [N m/rad] ESO disturbance gain k_b in d_est_dot = k_b (w_gyro - w_est); report eq. (35),
  # docs/model.md
  k_b_nm_rad: 0.005
  # [-] Wahba weights w_i of B = sum w_i s_i v_i^T, one per star, positive (only their ratios
  # matter); 1/3 each, report eq. (32), docs/model.md
  wahba_weights: [0.3333333333333333, 0.3333333333333333, 0.3333333333333333]
  # MEKF tuning (include/cubesat_adcs/core/fsw/mekf.h). Its noise model is the on-board
  # sensor datasheet (sensors/gyro/arw_deg_sqrt_h, rrw_deg_h_sqrt_h, star_tracker/accuracy_deg).
  mekf:
    # [deg] P0 attitude 1-sigma per axis at the first star fix (a Wahba fix: ~60 arcsec about
    # the boresight, 6 across; 1 deg is a safe margin)
    initial_attitude_sigma_deg: 1.0
    # [deg/h] P0 gyro-bias 1-sigma per axis (the STIM300's bias is of order 1 deg/h; 20 x)
    initial_bias_sigma_deg_h: 20.0
    # [-] chi-square (6 dof) probability of the innovation gate: a sample whose normalised
    # innovation squared is above the quantile (27.9) is rejected and counted
    gate_probability: 0.9999
    # [-] this many consecutive gated samples mean a change (a bias step), not an outlier
    change_consecutive_rejections: 3
    # [samples] sliding window of accepted normalised innovations for the change detector
    change_window_samples: 50
    # [-] chi-square (300 dof) probability bounding the window's sum
    change_window_probability: 0.999999
    # [deg/s] bias 1-sigma added per axis on a detected change (2 x a 0.05 deg/s step)
    change_bias_sigma_deg_s: 0.1
    # [deg] attitude 1-sigma added per axis on a detected change (2 mrad)
    change_attitude_sigma_deg: 0.1146
