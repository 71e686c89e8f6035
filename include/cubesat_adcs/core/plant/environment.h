// The space environment along the orbit: everything that does not depend on the attitude
// (position, velocity, Sun, shadow, density, air velocity with gusts, geomagnetic field),
// sampled at one instant. Torques then need only the attitude.
#pragma once

#include <cstdint>
#include <string>

#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/sun.h"
#include "cubesat_adcs/core/plant/atmosphere.h"
#include "cubesat_adcs/core/plant/igrf.h"
#include "cubesat_adcs/core/plant/torques.h"

namespace adcs {

struct EnvironmentParams {
  SunParams sun;
  double solar_flux_W_m2 = 0.0;            ///< F at 1 AU (eq. 29)
  double earth_rotation_rate_rad_s = 0.0;  ///< |w_E| = 2 pi / T_day
  std::string igrf_file;                   ///< resolved path of the coefficients file
  int igrf_degree = 13;
  double igrf_reference_radius_m = 0.0;
  double gust_max_speed_m_s = 0.0;  ///< gust magnitude ~ U[0, max]
  double gust_period_s = 0.0;       ///< a new gust every period
  TorqueSet torques;                ///< which torques act on the truth
};

/// The numeric keys of "environment/..." besides the Sun's (sunParamTable) and their bounds.
const ParamTable<EnvironmentParams>& environmentParamTable();
/// Check p.sun (validate(SunParams)) and every member against environmentParamTable();
/// throws std::invalid_argument "EnvironmentParams.<member> (key <key>): ...".
void validate(const EnvironmentParams& p);

/// Load "environment/..." (config/environment.yaml). The Earth radius comes from the orbit.
EnvironmentParams loadEnvironmentParams(const ParamReader& environment, double earth_radius_m);

/// Attitude-independent environment at one instant (all ECI, SI).
struct EnvironmentSample {
  double t_s = 0.0;
  OrbitState orbit;
  double altitude_m = 0.0;
  double gmst_rad = 0.0;
  Vec3 sun_dir_N = Vec3::UnitX();  ///< unit vector to the Sun
  double sun_distance_m = 0.0;
  double lit_fraction = 1.0;  ///< 0 umbra .. 1 sunlit
  double density_kg_m3 = 0.0;
  Vec3 gust_N = Vec3::Zero();      ///< gust velocity [m/s]
  Vec3 v_air_N = Vec3::Zero();     ///< w_E x r + gust [m/s]
  Vec3 b_N_T = Vec3::Zero();       ///< geomagnetic field [T]
  double srp_pressure_N_m2 = 0.0;  ///< P (1 AU / d)^2 times the lit fraction
};

/// Linear blend of two samples (a at f = 0, b at f = 1), for the integrator's inner stages.
EnvironmentSample blend(const EnvironmentSample& a, const EnvironmentSample& b, double f);

class Environment {
 public:
  Environment(const EnvironmentParams& p, const OrbitParams& orbit, const MissionClock& clock,
              ExponentialAtmosphere atmosphere, IgrfModel igrf, std::uint64_t run_seed);

  /// Not const: the Sun ephemeris caches its interpolation knots.
  EnvironmentSample sample(double t_s);
  /// Gust at t: piecewise constant, a pure function of (seed, floor(t / period)).
  Vec3 gust_N(double t_s) const;
  /// Geomagnetic field in ECI at a position and time [T].
  Vec3 magneticField_N(const Vec3& r_N_m, double t_s, double gmst_rad) const;

  /// Disturbance torques on the body for attitude A_BN with total dipole m_B.
  DisturbanceTorques torques(const EnvironmentSample& e, const Spacecraft& sc, const Mat3& A_BN,
                             const Vec3& dipole_B, const TorqueSet& which) const;

  const KeplerOrbit& orbit() const { return orbit_; }
  const MissionClock& clock() const { return clock_; }
  const EnvironmentParams& params() const { return p_; }
  SunModel& sun() { return sun_; }
  const ExponentialAtmosphere& atmosphere() const { return atmosphere_; }
  const IgrfModel& igrf() const { return igrf_; }

 private:
  EnvironmentParams p_;
  KeplerOrbit orbit_;
  MissionClock clock_;
  SunModel sun_;
  ExponentialAtmosphere atmosphere_;
  IgrfModel igrf_;
  double earth_radius_m_;
  std::uint64_t gust_seed_;
};

}  // namespace adcs
