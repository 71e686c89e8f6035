// Keplerian orbit (report section 2, docs/model.md "Orbit"): closed-form propagation through
// Kepler's equation, position and velocity in ECI from the perifocal frame
// A_P/N = R3(argp) R1(i) R3(RAAN).
#pragma once

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

struct OrbitParams {
  double earth_radius_m = 0.0;  ///< equatorial radius, altitude reference [m]
  double mu_m3_s2 = 0.0;        ///< gravitational parameter [m^3/s^2]
  double pericenter_altitude_m = 0.0;
  double apocenter_altitude_m = 0.0;
  double inclination_rad = 0.0;
  double raan_rad = 0.0;
  double arg_perigee_rad = 0.0;
  double true_anomaly0_rad = 0.0;  ///< true anomaly at t = 0
};

/// The keys of "orbit/..." (km and deg there, SI in the members) and their bounds.
const ParamTable<OrbitParams>& orbitParamTable();
/// Check every member against orbitParamTable(), and apocenter >= pericenter; throws
/// std::invalid_argument "OrbitParams.<member> (key <key>): ...".
void validate(const OrbitParams& p);

/// Load "orbit/..." (config/orbit.yaml); km and deg there, SI here.
OrbitParams loadOrbitParams(const ParamReader& orbit);

struct OrbitState {
  Vec3 r_N = Vec3::Zero();        ///< position, ECI [m]
  Vec3 v_N = Vec3::Zero();        ///< velocity, ECI [m/s]
  double true_anomaly_rad = 0.0;  ///< in [0, 2pi)
  double radius_m = 0.0;
  double true_anomaly_rate_rad_s = 0.0;  ///< theta_dot = |h| / r^2
};

class KeplerOrbit {
 public:
  /// Throws std::invalid_argument when the elements are not a closed orbit above the surface.
  explicit KeplerOrbit(const OrbitParams& p);

  OrbitState at(double t_s) const;
  double semiMajorAxis_m() const { return a_; }
  double eccentricity() const { return e_; }
  double meanMotion_rad_s() const { return n_; }
  double period_s() const;
  double mu_m3_s2() const { return mu_; }
  const Mat3& A_PN() const { return A_PN_; }
  /// Time of the k-th pericenter passage after t = 0 (k = 0 is the first at t >= 0).
  double pericenterTime_s(int k) const;
  /// True when a pericenter passage lies in (t0, t1].
  bool pericenterBetween(double t0_s, double t1_s) const;
  /// Mean anomaly at t [rad, unwrapped].
  double meanAnomaly_rad(double t_s) const { return M0_ + n_ * t_s; }

  /// Solve Kepler's equation E - e sin E = M (Newton, to machine precision).
  static double eccentricAnomaly(double M_rad, double e);

 private:
  double a_, e_, mu_, n_, p_, M0_;
  Mat3 A_PN_;
};

}  // namespace adcs
