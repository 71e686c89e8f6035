# 6U CubeSat, 3U x 2U x 1U (report section 4, table 3; docs/model.md "Spacecraft").
spacecraft:
  mass_kg: 8.0                     # M [kg]
  dimensions_m: [0.3, 0.2, 0.1]    # L = [Lx, Ly, Lz] [m]
  # Inertia about the CoM in BODY, row-major [kg m^2]: the box formula M (Ly^2 + Lz^2) / 12 etc.
  # = diag(1/30, 1/15, 13/150), the report's eqs. (3)-(5).
  inertia_kgm2: [0.033333333333333333, 0.0, 0.0,
                 0.0, 0.066666666666666667, 0.0,
                 0.0, 0.0, 0.086666666666666667]
  com_m: [0.015, 0.015, 0.015]     # centre of mass from the geometric centre [m]
  drag_coefficient: 2.10           # c_d, bluff body in free molecular flow
  residual_dipole_am2: [0.0015, 0.0077, 0.0015]  # mean residual dipole m, eq. (6) [A m^2]
  dipole_noise_sigma_am2: 1.0e-4   # on-board activity: Gauss-Markov 1-sigma per axis [A m^2]
  dipole_noise_tau_s: 100.0        # its correlation time [s]
  surfaces:                        # table 3: outward normal, area [m^2], position from the geometric centre [m]
    x_plus:  {normal: [1, 0, 0],  area_m2: 0.02, position_m: [0.15, 0, 0],  rho_s: 0.5, rho_d: 0.1}
    y_plus:  {normal: [0, 1, 0],  area_m2: 0.03, position_m: [0, 0.10, 0],  rho_s: 0.5, rho_d: 0.1}
    z_plus:  {normal: [0, 0, 1],  area_m2: 0.06, position_m: [0, 0, 0.05],  rho_s: 0.5, rho_d: 0.1}
    x_minus: {normal: [-1, 0, 0], area_m2: 0.02, position_m: [-0.15, 0, 0], rho_s: 0.5, rho_d: 0.1}
    y_minus: {normal: [0, -1, 0], area_m2: 0.03, position_m: [0, -0.10, 0], rho_s: 0.5, rho_d: 0.1}
    z_minus: {normal: [0, 0, -1], area_m2: 0.06, position_m: [0, 0, -0.05], rho_s: 0.5, rho_d: 0.1}
    panel_plus:  {normal: [0, 0, 1],  area_m2: 0.10, position_m: [0, 0, 0.05], rho_s: 0.8, rho_d: 0.1}
    panel_minus: {normal: [0, 0, -1], area_m2: 0.10, position_m: [0, 0, 0.05], rho_s: 0.8, rho_d: 0.1}
