# Keplerian orbit (report section 2, table 2; docs/model.md "Orbit").
orbit:
  earth_radius_km: 6378.137        # equatorial radius R, altitude reference and shadow radius [km]
  mu_km3_s2: 398600.4418           # Earth's gravitational parameter [km^3/s^2]
  pericenter_altitude_km: 400.0    # r_p - R [km] -> a = 6878.137 km, e = 0.0145388
  apocenter_altitude_km: 600.0     # r_a - R [km]
  inclination_deg: 6.0             # i [deg] (Kourou, Ariane 6)
  raan_deg: 0.0                    # right ascension of the ascending node [deg]
  arg_perigee_deg: 0.0             # argument of perigee [deg]
  true_anomaly0_deg: 0.0           # theta(t0) [deg]: the run starts at pericenter
