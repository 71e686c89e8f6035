# Space environment (report sections 2, 3 and 7; docs/model.md "Epoch, time, Earth rotation, Sun"
# and "Perturbation torques").
environment:
  sun_model: ephemeris             # ephemeris (ERFA eraEpv00) | report (circular, eq. after 5)
  report_sun_lambda0_deg: 0.0      # report model: Sun ecliptic longitude at t0 [deg]; 0 gives the report's eclipse table
  year_length_days: 365.2563194    # T_year of the report model and of the SUN frame rate [days]
  sun_ephemeris_knot_s: 60.0       # ERFA ephemeris evaluated every knot, interpolated between [s]
  eclipse_model: cylindrical       # cylindrical | conical (umbra/penumbra lit fraction)
  sun_radius_km: 695700.0          # solar radius for the conical shadow (IAU 2015 nominal) [km]
  solar_flux_w_m2: 1358.0          # F at 1 AU, eq. (29) [W/m^2]
  earth_rotation_period_s: 86164.1 # T_day of w_E = [0, 0, 2 pi / T_day], eq. (19) [s]
  igrf_file: data/igrf14coeffs.txt # IGRF-14 coefficients, relative to this directory
  igrf_degree: 13                  # spherical-harmonic degree of the field model (1..13)
  igrf_reference_radius_km: 6371.2 # IGRF reference radius [km]
  gust_max_speed_km_h: 300.0       # gust speed ~ U[0, max], random direction (docs/model.md) [km/h]
  gust_period_s: 10.0              # a new gust every period [s]
  torques: [gg, ad, mf, srp]       # disturbance torques acting on the truth: gg, ad, mf, srp
  atmosphere:                      # table 9 (eq. 18): rho = rho_k exp(-(h - h_k) / H_k)
    altitude_km: [250, 300, 350, 400, 450, 500, 600, 700, 800, 900, 1000]                 # h(k) [km]
    density_kg_km3: [7.248e-2, 2.418e-2, 9.158e-3, 3.725e-3, 1.585e-3, 6.967e-4,
                     1.454e-4, 3.614e-5, 1.170e-5, 5.245e-6, 3.019e-6]                     # rho(k) [kg/km^3]
    scale_height_km: [45.546, 53.628, 53.298, 58.515, 60.828, 63.822,
                      71.835, 88.667, 124.64, 181.05, 268.00]                               # H(k) [km]
    density_scale: 1.0             # [-] every rho(k) is multiplied by this (beyond the report: solar activity, Monte Carlo)
