# Flight-software torque allocation and the reaction-wheel desaturation law (report section
# 6.2, eqs. 14-16, docs/model.md "Actuators"). When and how long to desaturate (pericenter,
# high momentum) is the mode machine's: config/control.yaml, control/modes.
allocation:
  # [s] time constant tau_d of the desaturation law h_dot = -h / tau_d (each wheel rate then
  # clamped to its torque limit); docs/model.md "Actuators".
  desaturation_tau_s: 5.0
  # [N m] a square wave of this torque in the four wheels' null space, which the body never
  # sees: every wheel is then commanded at every tick, so a failed one is found within the
  # failure detector's persistence (1 s) even in quiet pointing, where the commands are
  # below fault_detection/wheel_min_torque_nm (measured: a wheel failed at 3000 s was
  # declared at 3103.5 s without it). 2e-5 N m moves the null-space momentum by 1e-5 N m s
  # (0.05 % of h_max); 0 turns it off. With three wheels left there is no null space.
  wheel_probe_torque_nm: 2.0e-5
  # [s] period of the square wave
  wheel_probe_period_s: 2.0
  # When a desaturation is done (DesaturationMonitor, allocator.h): no jet pulse would
  # reduce |A h| any further and the wheels' null-space momentum (A n = 0) no longer bleeds.
  desaturation_done:
    # [-] null-space momentum below this fraction of h_max counts as bled
    null_floor_fraction: 0.01
    # [-] ... or shrinking by less than this fraction of itself per tick: the allocator bleeds
    # it by dt / tau_d = 2 % per tick while it desaturates, so below 0.5 % it has stopped (a
    # failed wheel's share cannot move)
    null_bleed_fraction_per_tick: 0.005
  # Actuator fault detection (beyond the report; fault_detection.h in
  # include/cubesat_adcs/core/fsw): FaultStage in the estimator node states the verdicts
  # (fsw/faults); the allocator accommodates them (stuck-open or stuck-closed jet, failed
  # wheel) and the mode manager enters SAFE on a jet fault.
  fault_detection:
    # [-] the momentum residual above this fraction of the smallest single-jet torque (min
    # |T_thr_j| = 4.9e-4 N m) plus its model-error bound is an actuator fault; a hypothesis
    # whose predicted residual stays within this fraction of |T_thr_j| (plus the bound)
    # isolates that jet. The environment gives < 1e-6 N m, so 0.3 is far from both.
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
    # [-] bound on the error of the delivered torque the flight software knows, as a fraction
    # of it: jet thrust +-5 %, direction 1.5 deg (3 x 0.5 deg), the lever arms' CoM +-5 mm on
    # 0.05-0.15 m, about 3 sigma of config/campaigns/default.yaml together
    torque_uncertainty_fraction: 0.1
    # [1/s] bandwidth of the momentum residual (time constant 0.5 s): a stuck jet shows within
    # about 1 s, and the gyro noise it passes (K J sigma_w ~ 2.4e-5 N m) stays far below the
    # 1.5e-4 N m threshold
    residual_gain_1_s: 2.0
