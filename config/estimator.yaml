# Flight-side attitude determination (report section 8, eqs. 32-35; docs/model.md
# "Attitude determination"): Wahba by SVD from the star tracker, gyro propagation in between, and the
# extended state observer (ESO) for the body rate and the disturbance torque.
estimator:
  # [1/s] ESO rate gain k_a in w_est_dot = I^-1(-w_est x I w_est + d_est + T_p)
  # + k_a (w_gyro - w_est); report eq. (35), docs/model.md
  k_a_1_s: 0.05
  # [N m/rad] ESO disturbance gain k_b in d_est_dot = k_b (w_gyro - w_est); report eq. (35),
  # docs/model.md
  k_b_nm_rad: 0.005
  # [-] Wahba weights w_i of B = sum w_i s_i v_i^T, one per star, positive (only their ratios
  # matter); 1/3 each, report eq. (32), docs/model.md
  wahba_weights: [0.3333333333333333, 0.3333333333333333, 0.3333333333333333]
