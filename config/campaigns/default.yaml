# The default Monte Carlo campaign over the default mission: wheels and jets, MEKF,
# detumbling (2560 s) + one orbit (5677 s). `make campaign RUNS=N` or
#   adcs_campaign run --spec config/campaigns/default.yaml --runs 200 --out runs/campaign
# The truth is dispersed (plant: overrides); the flight software keeps the nominal values.
# Convention: a tolerance "+-X" of the brief is a normal distribution with 3 sigma = X,
# truncated at 3 sigma; "sigma X" is a 1-sigma value. Units are in the parameter names.
name: default
description: >-
  Default mission (wheels_and_jets, mekf, detumbling + one orbit) with the truth dispersed
  around the nominal configuration: initial conditions, mass properties, disturbance
  coefficients, sensor noise and alignment, jet and wheel hardware, epoch within a year.
seed: 20240922                   # campaign master seed: every run's inputs derive from it
confidence: 0.9                  # default confidence of the percentile verdicts
mission:
  duration_s: 8237               # 2560 s detumbling allowance + one orbit of 5677 s
  actuators: wheels_and_jets
  estimator: mekf
  # config_dir: the package's config/ (the default)
dispersions:
  initial_rate_deg_s:            # nominal [12, -9, -11] deg/s, +-2 deg/s per axis
    {dist: normal, sigma: 0.6667, truncate: 3}
  initial_attitude:              # any orientation at separation
    {dist: uniform_rotation}
  inertia_principal_kgm2:        # +-5 % per principal moment (mass model uncertainty)
    {dist: normal, sigma_fraction: 0.01667, truncate: 3}
  inertia_rotation_deg:          # principal axes misknown by 2 deg (1 sigma per axis)
    {dist: uniform_rotation, sigma_deg: 2.0}
  com_m:                         # +-5 mm per axis about the nominal CoM
    {dist: normal, sigma: 0.001667, truncate: 3}
  residual_dipole_am2:           # +-50 % of the nominal residual dipole
    {dist: normal, sigma_fraction: 0.1667, truncate: 3}
  drag_coefficient:              # c_d 2.1 +-10 %
    {dist: normal, sigma_fraction: 0.0333, truncate: 3}
  srp_rho_s:                     # specular reflectivity +-0.1 per surface
    {dist: normal, sigma: 0.0333, truncate: 3}
  density_scale:                 # solar activity: x U[0.5, 2] on the tabulated density
    {dist: uniform, low: 0.5, high: 2.0}
  gyro_arw_deg_sqrt_h:           # +-20 % of the datasheet ARW
    {dist: normal, sigma_fraction: 0.0667, truncate: 3}
  gyro_rrw_deg_h_sqrt_h:         # +-20 % of the RRW
    {dist: normal, sigma_fraction: 0.0667, truncate: 3}
  gyro_initial_bias_deg_h:       # turn-on bias, 1 deg/h (1 sigma) per axis
    {dist: normal, mean: 0.0, sigma: 1.0}
  star_tracker_accuracy_deg:     # +-20 % of the datasheet accuracy
    {dist: normal, sigma_fraction: 0.0667, truncate: 3}
  star_tracker_misalignment_deg: # mounting misalignment, 0.01 deg (1 sigma) per axis
    {dist: uniform_rotation, sigma_deg: 0.01}
  jet_thrust_scale:              # +-5 % thrust
    {dist: normal, sigma: 0.01667, truncate: 3}
  jet_misalignment_deg:          # thrust direction in the y-z plane, 0.5 deg (1 sigma) per jet
    {dist: normal, sigma: 0.5, truncate: 3}
  wheel_max_torque_nm:           # +-5 % of the wheel torque limit
    {dist: normal, sigma_fraction: 0.01667, truncate: 3}
  wheel_max_momentum_nms:        # +-5 % of the wheel momentum capacity
    {dist: normal, sigma_fraction: 0.01667, truncate: 3}
  epoch_window_s:                # launch any time within a year of the nominal epoch
    {dist: uniform, low: 0, high: 31557600}
# What a flight review asks of each phase (docs/results.md "The flight software in its own
# Monte Carlo"); percentiles at the default confidence (90 %), max/min over every run.
requirements:
  # Detumbling: the report's requirement, |w| < 1 deg/s within 2500 s (3000 s allowed here),
  # and its fine phase, which ends near 0.03 deg/s (report section 7): |w| at the first SLEW
  # tick below 0.1 deg/s in every run, and the fine phase done within 10 minutes.
  detumble_time_s: {p99: "< 3000"}
  rate_after_fine_deg_s: {max: "< 0.1"}
  DETUMBLE_FINE_time_s: {p99: "< 600"}
  # Detumbling propellant: at most twice the nominal mission's 3.19 g (report table 9).
  propellant_detumble_g: {max: "< 6.4"}
  # No fault is injected: no SAFE entry in any run (a false alarm).
  safe_entries: {max: "< 1"}
  # Pointing: the Sun-pointing steady error, p95 over runs of each run's p95.
  sun_pointing_error_steady_deg: {p95_of_p95: "< 0.2"}
  # Propellant per orbit of pointing: the report's jets-only figure (12.9 g) with margin.
  propellant_per_orbit_g: {max: "< 15"}
  # Wheels: no wheel above the desaturation trigger (0.8 h_max, config/allocation.yaml).
  peak_wheel_momentum_fraction: {max: "< 0.8"}   # peak |h_i| / the run's own h_max
