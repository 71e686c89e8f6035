# Actuator hardware of the 6U CubeSat: four on/off jets and four reaction wheels
# (report section 6, docs/model.md "Actuators"). Vectors are in BODY axes.
actuators:
  # Constant-thrust jets, report section 6.1, table 6 (Micro Aerospace Solutions M005).
  # Every child map other than the four scalar keys is one jet; exactly 4 are required and
  # their sorted names (jet_1..jet_4) fix the column order of T_thr (report eq. 12).
  jets:
    thrust_n: 0.005  # [N] thrust of one open jet; report table 6
    isp_s: 150.0  # [s] specific impulse, mass flow F / (Isp g0); report table 6
    min_impulse_bit_ns: 1.7e-4  # [N s] smallest deliverable impulse; report table 6
    # A latch valve upstream of the four jets (beyond the report, as in most propulsion
    # systems): the flight software closes it when a jet is stuck open, which stops that
    # jet too (docs/model.md "Modes", SAFE). false: no valve; a stuck jet is then balanced.
    latch_valve: true
    # position_m: [m] nozzle position from the GEOMETRIC centre (the loader subtracts the
    # CoM), [-Lx/2, -/+Ly/4, -/+Lz/4] with L = [0.3, 0.2, 0.1] m; report table 7.
    # inclination_deg: [deg] angle delta from -Y in the y-z plane, thrust direction
    # d = [0, -cos(delta), sin(delta)]; report table 7, docs/model.md "Actuators".
    jet_1:
      position_m: [-0.15, -0.05, -0.025]  # [m] location [-y0, -z0]; report table 7
      inclination_deg: -25.0  # [deg] report table 7
    jet_2:
      position_m: [-0.15, 0.05, -0.025]  # [m] location [+y0, -z0]; report table 7
      inclination_deg: -155.0  # [deg] report table 7
    jet_3:
      position_m: [-0.15, 0.05, 0.025]  # [m] location [+y0, +z0]; report table 7
      inclination_deg: 155.0  # [deg] report table 7
    jet_4:
      position_m: [-0.15, -0.05, 0.025]  # [m] location [-y0, +z0]; report table 7
      inclination_deg: 25.0  # [deg] report table 7
  # Reaction wheels in a pyramid, report section 6.2, table 8 (NanoAvionics 4RW).
  # Every child map other than the two scalar keys is one wheel; exactly 4 are required and
  # their sorted names (rw_1..rw_4) fix the column order of A_RW.
  wheels:
    max_torque_nm: 0.0032  # [N m] per-wheel torque limit |h_dot_i|; report table 8
    max_momentum_nms: 0.020  # [N m s] per-wheel momentum storage |h_i|; report table 8
    # axis: [-] spin axis in BODY, normalised by the loader; column i of the report's
    # A_RW (section 6.2) times sqrt(3).
    rw_1:
      axis: [-1.0, -1.0, 1.0]  # [-] report section 6.2, A_RW column 1
    rw_2:
      axis: [1.0, -1.0, 1.0]  # [-] report section 6.2, A_RW column 2
    rw_3:
      axis: [1.0, 1.0, 1.0]  # [-] report section 6.2, A_RW column 3
    rw_4:
      axis: [-1.0, 1.0, 1.0]  # [-] report section 6.2, A_RW column 4
