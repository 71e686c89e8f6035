# Run 361 of `adcs_campaign run --spec config/campaigns/default.yaml --runs 1000` (campaign
# seed 20240922): the fine phase ended at 2575.6 s on the observer's rate estimate, 0.038
# deg/s, with the body at 0.142 deg/s (docs/results.md "Detumbling that stalls"). Its stored
# inputs, as the campaign wrote them; test_monte_carlo_cases runs it.
# adcs_campaign run 361 (seed 1966019781): plant-only dispersions under plant:
mission: {epoch_utc: '2025-07-16T23:47:42'}
plant:
  actuators:
    jets:
      jet_1: {inclination_deg: -24.160658752540325}
      jet_2: {inclination_deg: -156.39324768103006}
      jet_3: {inclination_deg: 155.6558248279371}
      jet_4: {inclination_deg: 24.192801519697614}
      thrust_n: 0.004968147157713447
    wheels: {max_momentum_nms: 0.019841427784006143, max_torque_nm: 0.003198570013893758}
  environment:
    atmosphere: {density_scale: 1.0003842589195882}
  mission:
    initial_attitude_A_BN: [-0.32483687134761974, -0.9248894427662258, 0.19763735900044496, 0.7242324097357524,
      -0.37764922462133943, -0.5769475537960507, 0.6082502969184935, -0.04427845754406917, 0.792509302466591]
    initial_rate_deg_s: [11.800067763581914, -8.877822191208981, -11.79390071038382]
  sensors:
    gyro:
      arw_deg_sqrt_h: 0.161100912390381
      initial_bias_deg_h: [-0.5940522237569323, -1.156162271509942, -0.11712462760686641]
      rrw_deg_h_sqrt_h: 0.30029057101368156
    star_tracker:
      a_b_s: [-1.5094266147258862e-05, 0.9999999997104346, 1.8742832757225073e-05, -0.9999999963561214,
        -1.5095840926573937e-05, 8.40230494783263e-05, 8.40233323928146e-05, -1.8741564422672123e-05,
        0.9999999962944167]
      accuracy_deg: 0.0028262088632051183
  spacecraft:
    com_m: [0.012854865473320997, 0.015631567370363905, 0.01778322538350712]
    drag_coefficient: 2.2477231246100984
    inertia_kgm2: [0.03367615011194363, -0.001114864497020556, 0.004057211314064902, -0.001114864497020556,
      0.06487866442031259, -0.0004960646454270241, 0.004057211314064902, -0.0004960646454270241, 0.08697512041609924]
    residual_dipole_am2: [0.0008801577238919556, 0.006226222615454655, 0.0012151448342759977]
    surfaces:
      panel_minus: {rho_s: 0.7596530940937847}
      panel_plus: {rho_s: 0.787109131561977}
      x_minus: {rho_s: 0.5473791568683719}
      x_plus: {rho_s: 0.4657741225065945}
      y_minus: {rho_s: 0.596123055853452}
      y_plus: {rho_s: 0.5313320985161544}
      z_minus: {rho_s: 0.48307946944417385}
      z_plus: {rho_s: 0.5310627473837184}
