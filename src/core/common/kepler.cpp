#include "cubesat_adcs/core/common/kepler.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

const ParamTable<OrbitParams>& orbitParamTable() {
  using P = OrbitParams;
  const Bounds angle = Bounds::closed(-360.0, 360.0);
  static const ParamTable<P> table{
      "OrbitParams",
      {{"earth_radius_km", "earth_radius_m", &P::earth_radius_m, units::km(), Bounds::positive(),
        "equatorial radius, the altitudes' reference"},
       {"mu_km3_s2", "mu_m3_s2", &P::mu_m3_s2, units::km3PerS2(), Bounds::positive(),
        "gravitational parameter"},
       {"pericenter_altitude_km", "pericenter_altitude_m", &P::pericenter_altitude_m, units::km(),
        Bounds::positive(), "above earth_radius"},
       {"apocenter_altitude_km", "apocenter_altitude_m", &P::apocenter_altitude_m, units::km(),
        Bounds::positive(), "above earth_radius, not below the pericenter's"},
       {"inclination_deg", "inclination_rad", &P::inclination_rad, units::deg(),
        Bounds::closed(0.0, 180.0), "inclination"},
       {"raan_deg", "raan_rad", &P::raan_rad, units::deg(), angle, "right ascension of the node"},
       {"arg_perigee_deg", "arg_perigee_rad", &P::arg_perigee_rad, units::deg(), angle,
        "argument of perigee"},
       {"true_anomaly0_deg", "true_anomaly0_rad", &P::true_anomaly0_rad, units::deg(), angle,
        "true anomaly at t = 0"}}};
  return table;
}

void validate(const OrbitParams& p) {
  validateFields(orbitParamTable(), p);
  if (!(p.apocenter_altitude_m >= p.pericenter_altitude_m)) {
    throw std::invalid_argument(
        "OrbitParams.apocenter_altitude_m: must not be below pericenter_altitude_m");
  }
}

OrbitParams loadOrbitParams(const ParamReader& r) {
  OrbitParams p;
  loadFields(r, orbitParamTable(), p);
  if (p.apocenter_altitude_m < p.pericenter_altitude_m) {
    r.fail("apocenter_altitude_km", "must not be below pericenter_altitude_km");
  }
  return p;
}

KeplerOrbit::KeplerOrbit(const OrbitParams& p) {
  validate(p);
  const double rp = p.earth_radius_m + p.pericenter_altitude_m;
  const double ra = p.earth_radius_m + p.apocenter_altitude_m;
  a_ = 0.5 * (rp + ra);
  e_ = (ra - rp) / (ra + rp);
  mu_ = p.mu_m3_s2;
  n_ = std::sqrt(mu_ / (a_ * a_ * a_));
  p_ = a_ * (1.0 - e_ * e_);
  A_PN_ = R3(p.arg_perigee_rad) * R1(p.inclination_rad) * R3(p.raan_rad);
  // Mean anomaly at t = 0 from the initial true anomaly.
  const double th = p.true_anomaly0_rad;
  const double E0 = 2.0 * std::atan2(std::sqrt(1.0 - e_) * std::sin(0.5 * th),
                                     std::sqrt(1.0 + e_) * std::cos(0.5 * th));
  M0_ = E0 - e_ * std::sin(E0);
}

double KeplerOrbit::period_s() const { return kTwoPi / n_; }

double KeplerOrbit::eccentricAnomaly(double M, double e) {
  const double Mw = std::remainder(M, kTwoPi);
  double E = (e < 0.8) ? Mw : kPi;
  for (int i = 0; i < 50; ++i) {
    const double f = E - e * std::sin(E) - Mw;
    const double dE = f / (1.0 - e * std::cos(E));
    E -= dE;
    if (std::abs(dE) < 1e-15) break;
  }
  return E;
}

OrbitState KeplerOrbit::at(double t_s) const {
  const double E = eccentricAnomaly(meanAnomaly_rad(t_s), e_);
  const double cE = std::cos(E), sE = std::sin(E);
  const double sq = std::sqrt(1.0 - e_ * e_);
  const double r = a_ * (1.0 - e_ * cE);
  // Perifocal position and velocity.
  const Vec3 r_P(a_ * (cE - e_), a_ * sq * sE, 0.0);
  const double Edot = n_ / (1.0 - e_ * cE);
  const Vec3 v_P(-a_ * sE * Edot, a_ * sq * cE * Edot, 0.0);
  OrbitState s;
  s.r_N = A_PN_.transpose() * r_P;
  s.v_N = A_PN_.transpose() * v_P;
  s.radius_m = r;
  double th = std::atan2(sq * sE, cE - e_);
  if (th < 0.0) th += kTwoPi;
  s.true_anomaly_rad = th;
  s.true_anomaly_rate_rad_s = std::sqrt(mu_ * p_) / (r * r);
  return s;
}

double KeplerOrbit::pericenterTime_s(int k) const {
  // Pericenter when M = 2 pi j. First j with 2 pi j >= M0.
  const double j0 = std::ceil(M0_ / kTwoPi - 1e-12);
  return ((j0 + k) * kTwoPi - M0_) / n_;
}

bool KeplerOrbit::pericenterBetween(double t0_s, double t1_s) const {
  const double j0 = std::floor(meanAnomaly_rad(t0_s) / kTwoPi);
  const double j1 = std::floor(meanAnomaly_rad(t1_s) / kTwoPi);
  return j1 > j0;
}

}  // namespace adcs
