#include "cubesat_adcs/core/common/sun.h"

#include <erfa.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

const ParamTable<SunParams>& sunParamTable() {
  using P = SunParams;
  static const ParamTable<P> table{"SunParams",
                                   {{nullptr, "earth_radius_m", &P::earth_radius_m, units::si("m"),
                                     Bounds::positive(), "shadow radius (orbit/earth_radius_km)"}}};
  return table;
}

const ParamTable<SunParams>& sunReportTable() {
  using P = SunParams;
  static const ParamTable<P> table{
      "SunParams",
      {{"report_sun_lambda0_deg", "report_lambda0_rad", &P::report_lambda0_rad, units::deg(),
        Bounds::closed(-360.0, 360.0), "ecliptic longitude of the Sun at t = 0"},
       {"year_length_days", "year_length_s", &P::year_length_s, units::days(), Bounds::positive(),
        "T_year"}}};
  return table;
}

const ParamTable<SunParams>& sunEphemerisTable() {
  using P = SunParams;
  static const ParamTable<P> table{
      "SunParams",
      {{"sun_ephemeris_knot_s", "ephemeris_knot_s", &P::ephemeris_knot_s, units::si("s"),
        Bounds::closed(1e-3, 3600.0), "ERFA every knot, interpolated between"}}};
  return table;
}

const ParamTable<SunParams>& sunConicalTable() {
  using P = SunParams;
  static const ParamTable<P> table{"SunParams",
                                   {{"sun_radius_km", "sun_radius_m", &P::sun_radius_m, units::km(),
                                     Bounds::positive(), "the Sun's radius"}}};
  return table;
}

void validate(const SunParams& p) {
  validateFields(sunParamTable(), p);
  if (p.model == SunModelKind::kReport) validateFields(sunReportTable(), p);
  if (p.model == SunModelKind::kEphemeris) validateFields(sunEphemerisTable(), p);
  if (p.eclipse == EclipseModelKind::kConical) validateFields(sunConicalTable(), p);
}

SunParams loadSunParams(const ParamReader& r, double earth_radius_m) {
  SunParams p;
  const std::string model = r.choice("sun_model", {"ephemeris", "report"});
  p.model = model == "report" ? SunModelKind::kReport : SunModelKind::kEphemeris;
  const std::string eclipse = r.choice("eclipse_model", {"cylindrical", "conical"});
  p.eclipse = eclipse == "conical" ? EclipseModelKind::kConical : EclipseModelKind::kCylindrical;
  // Every model's keys, whichever model is chosen: a switch of model in an override file
  // finds them valid.
  loadFields(r, sunReportTable(), p);
  loadFields(r, sunEphemerisTable(), p);
  loadFields(r, sunConicalTable(), p);
  p.earth_radius_m = earth_radius_m;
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
  validate(p);
  if (p.model == SunModelKind::kReport) n_sun_rad_s_ = kTwoPi / p.year_length_s;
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
