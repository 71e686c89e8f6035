# Flight-software torque allocation and the reaction-wheel desaturation law (report section
# 6.2, eqs. 14-16, docs/model.md "Actuators"). When and how long to desaturate (pericenter,
# high momentum) is the mode machine's: config/control.yaml, control/modes.
allocation:
  # [s] time constant tau_d of the desaturation law h_dot = -h / tau_d (each wheel rate then
  # clamped to its torque limit); docs/model.md "Actuators".
  desaturation_tau_s: 5.0
  # Actuator fault detection (beyond the report; include/.../allocation/fault_detection.h).
  # The allocator accommodates what it isolates (stuck-open jet, failed wheel) and the mode
  # manager enters SAFE on a stuck-open jet.
  fault_detection:
    # [-] |d_est| above this fraction of the smallest single-jet torque (min |T_thr_j| =
    # 4.9e-4 N m) is an actuator fault; d_est within this fraction of |T_thr_j| of a jet's
    # torque isolates that jet. The environment gives < 1e-6 N m, so 0.3 is far from both.
    stuck_jet_torque_fraction: 0.3
    # [-] a wheel misses when its momentum change over a tick differs from h_dot dt by more
    # than this fraction (the tachometer is exact in this model; a real one needs more).
    wheel_residual_fraction: 0.5
    # [N m] wheel commands below this are not tested (a failed wheel that is not asked for
    # torque does no harm)
    wheel_min_torque_nm: 1.0e-6
    # [s] a symptom must last this long before it is declared (10 ticks)
    persistence_s: 1.0
    # [kg m^2] bound on the on-board inertia's error ||J_true - J_onboard||_2: both stuck-jet
    # tests widen by this times |w|^2 (the gyroscopic torque of the error, which the observer
    # takes for a disturbance). 0.008 = 9 % of the largest principal moment, about 3 sigma of
    # config/campaigns/default.yaml (+-5 % moments, 2 deg axes); a stuck jet (>= 4.9e-4 N m)
    # is then isolated only below |w| of about 0.2 rad/s (11 deg/s).
    inertia_uncertainty_kgm2: 0.008
