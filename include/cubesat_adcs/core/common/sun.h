// The Sun (docs/model.md "Epoch, time, Earth rotation, Sun"): the ERFA ephemeris or the report's
// circular model, and the Earth's shadow (cylindrical, or conical with the lit fraction in the
// penumbra). ECI in this project is the mean equator and equinox of the epoch: the frame GMST is
// measured in (ECEF = R3(GMST) ECI), so the ephemeris is precessed from ICRS to it once.
#pragma once

#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

enum class SunModelKind { kEphemeris, kReport };
enum class EclipseModelKind { kCylindrical, kConical };

struct SunParams {
  SunModelKind model = SunModelKind::kEphemeris;
  double report_lambda0_rad = 0.0;  ///< ecliptic longitude of the Sun at t = 0 (report model)
  double year_length_s = 0.0;       ///< T_year of the report model [s]
  EclipseModelKind eclipse = EclipseModelKind::kCylindrical;
  double earth_radius_m = 0.0;    ///< shadow radius [m]
  double sun_radius_m = 0.0;      ///< for the conical model [m]
  double ephemeris_knot_s = 0.0;  ///< ERFA is evaluated every knot and interpolated [s]
};

/// The Sun's bounds, one table per model that uses them: every model (the Earth radius,
/// filled from the orbit), the report model (report_sun_lambda0_deg, year_length_days), the
/// ephemeris (sun_ephemeris_knot_s) and the conical shadow (sun_radius_km).
const ParamTable<SunParams>& sunParamTable();
const ParamTable<SunParams>& sunReportTable();
const ParamTable<SunParams>& sunEphemerisTable();
const ParamTable<SunParams>& sunConicalTable();
/// Check the members the chosen models use against their tables; throws
/// std::invalid_argument "SunParams.<member> (key <key>): ...".
void validate(const SunParams& p);

/// Load the Sun and shadow keys of "environment/..." (config/environment.yaml: sun_model,
/// report_sun_lambda0_deg, year_length_days, sun_ephemeris_knot_s, eclipse_model,
/// sun_radius_km); the Earth radius comes from the orbit. Errors name the key.
SunParams loadSunParams(const ParamReader& environment, double earth_radius_m);

class SunModel {
 public:
  SunModel(const SunParams& p, const MissionClock& clock);
  /// Geocentric position of the Sun in ECI at sim time t [m]. With the ephemeris the
  /// ERFA series (eraEpv00, tens of microseconds) is evaluated at knots ephemeris_knot_s
  /// apart and interpolated linearly (error below 1e-10 rad for a 60 s knot spacing);
  /// the two bracketing knots are cached, so this is not const and not thread-safe.
  Vec3 position_N(double t_s);
  /// The ERFA ephemeris itself, without interpolation [m].
  Vec3 ephemerisPosition_N(double t_s) const;
  /// Fraction of the solar disc visible from r_N (0 umbra, 1 full sunlight).
  double litFraction(const Vec3& r_N, const Vec3& sun_N) const;
  const SunParams& params() const { return p_; }

 private:
  SunParams p_;
  MissionClock clock_;
  double obliquity_rad_;
  Mat3 precession_;  ///< ICRS -> mean equator and equinox of the epoch (eraPmat06)
  double n_sun_rad_s_;
  long knot_index_ = -1;  ///< index of the cached left knot, -1 when empty
  Vec3 knot0_N_ = Vec3::Zero();
  Vec3 knot1_N_ = Vec3::Zero();
};

/// Fraction of a disc of angular radius a visible past an occulting disc of angular
/// radius b whose centre is c away (all angles in rad): 1 - overlap area / (pi a^2).
double discVisibleFraction(double a_rad, double b_rad, double c_rad);

}  // namespace adcs
