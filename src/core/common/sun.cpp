#include "cubesat_adcs/core/common/sun.h"

#include <erfa.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

SunParams loadSunParams(const ParamReader& r, double earth_radius_m) {
  SunParams p;
  const std::string model = r.choice("sun_model", {"ephemeris", "report"});
  p.model = model == "report" ? SunModelKind::kReport : SunModelKind::kEphemeris;
  p.report_lambda0_rad = r.inRange("report_sun_lambda0_deg", -360.0, 360.0) * kDegToRad;
  p.year_length_s = r.positive("year_length_days") * kSecondsPerDay;
  p.ephemeris_knot_s = r.inRange("sun_ephemeris_knot_s", 1e-3, 3600.0);
  const std::string eclipse = r.choice("eclipse_model", {"cylindrical", "conical"});
  p.eclipse = eclipse == "conical" ? EclipseModelKind::kConical : EclipseModelKind::kCylindrical;
  p.earth_radius_m = earth_radius_m;
  p.sun_radius_m = r.positive("sun_radius_km") * 1e3;
  return p;
}

SunModel::SunModel(const SunParams& p, const MissionClock& clock)
    : p_(p), clock_(clock), obliquity_rad_(obliquityRad(clock.epoch())), n_sun_rad_s_(0.0) {
  const UtcJd tt0 = utcToTt(clock.epoch());
  double rbp[3][3];
  eraPmat06(tt0.jd1, tt0.jd2, rbp);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) precession_(i, j) = rbp[i][j];
  }
  if (!(p.earth_radius_m > 0.0)) throw std::invalid_argument("sun: earth_radius must be positive");
  if (p.model == SunModelKind::kReport) {
    if (!(p.year_length_s > 0.0)) throw std::invalid_argument("sun: year_length must be positive");
    n_sun_rad_s_ = kTwoPi / p.year_length_s;
  }
  if (p.model == SunModelKind::kEphemeris && !(p.ephemeris_knot_s > 0.0)) {
    throw std::invalid_argument("sun: ephemeris_knot_s must be positive");
  }
  if (p.eclipse == EclipseModelKind::kConical && !(p.sun_radius_m > 0.0)) {
    throw std::invalid_argument("sun: sun_radius must be positive for the conical shadow");
  }
}

Vec3 SunModel::position_N(double t_s) {
  if (p_.model == SunModelKind::kEphemeris) {
    const double u = t_s / p_.ephemeris_knot_s;
    const long k = static_cast<long>(std::floor(u));
    if (k != knot_index_) {
      if (knot_index_ >= 0 && k == knot_index_ + 1) {
        knot0_N_ = knot1_N_;
      } else {
        knot0_N_ = ephemerisPosition_N(k * p_.ephemeris_knot_s);
      }
      knot1_N_ = ephemerisPosition_N((k + 1) * p_.ephemeris_knot_s);
      knot_index_ = k;
    }
    const double f = u - static_cast<double>(k);
    return (1.0 - f) * knot0_N_ + f * knot1_N_;
  }
  return ephemerisPosition_N(t_s);
}

Vec3 SunModel::ephemerisPosition_N(double t_s) const {
  if (p_.model == SunModelKind::kReport) {
    // r_S = R1^T(eps) R3^T(lambda0 + n_S t) [1 AU, 0, 0]
    const Vec3 r_ecl(kAstronomicalUnit_m, 0.0, 0.0);
    return R1(obliquity_rad_).transpose() *
           (R3(p_.report_lambda0_rad + n_sun_rad_s_ * t_s).transpose() * r_ecl);
  }
  const UtcJd tt = utcToTt(clock_.utc(t_s));
  double pvh[2][3], pvb[2][3];
  // TDB ~ TT to 2 ms: negligible for the Sun direction. eraEpv00 is in the ICRS (J2000)
  // axes; precess to the mean equator and equinox of the epoch, the ECI of this project.
  eraEpv00(tt.jd1, tt.jd2, pvh, pvb);
  return -kAstronomicalUnit_m * (precession_ * Vec3(pvh[0][0], pvh[0][1], pvh[0][2]));
}

double discVisibleFraction(double a, double b, double c) {
  if (c >= a + b) return 1.0;                      // no overlap
  if (c <= b - a) return 0.0;                      // occulting disc covers the Sun's disc
  if (c <= a - b) return 1.0 - (b * b) / (a * a);  // annular: occulter inside the disc
  // Partial overlap (two circular segments), Montenbruck & Gill eq. 3.87 ff.
  const double x = (c * c + a * a - b * b) / (2.0 * c);
  const double y = std::sqrt(std::max(a * a - x * x, 0.0));
  const double area = a * a * std::acos(std::clamp(x / a, -1.0, 1.0)) +
                      b * b * std::acos(std::clamp((c - x) / b, -1.0, 1.0)) - c * y;
  return 1.0 - area / (kPi * a * a);
}

double SunModel::litFraction(const Vec3& r_N, const Vec3& sun_N) const {
  if (p_.eclipse == EclipseModelKind::kCylindrical) {
    const Vec3 s = sun_N.normalized();
    const double along = r_N.dot(s);
    if (along >= 0.0) return 1.0;
    return (r_N - along * s).norm() < p_.earth_radius_m ? 0.0 : 1.0;
  }
  const Vec3 to_sun = sun_N - r_N;
  const double a = std::asin(std::min(1.0, p_.sun_radius_m / to_sun.norm()));
  const double b = std::asin(std::min(1.0, p_.earth_radius_m / r_N.norm()));
  const double c = std::acos(std::clamp((-r_N).normalized().dot(to_sun.normalized()), -1.0, 1.0));
  return discVisibleFraction(a, b, c);
}

}  // namespace adcs
