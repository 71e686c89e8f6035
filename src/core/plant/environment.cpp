#include "cubesat_adcs/core/plant/environment.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/frames.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/random.h"

namespace adcs {

namespace {
// splitmix64: a counter-based generator, so a gust is a pure function of its interval.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
double unit(std::uint64_t x) { return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0); }
}  // namespace

const ParamTable<EnvironmentParams>& environmentParamTable() {
  using P = EnvironmentParams;
  static const ParamTable<P> table{
      "EnvironmentParams",
      {{"solar_flux_w_m2", "solar_flux_W_m2", &P::solar_flux_W_m2, units::si("W/m^2"),
        Bounds::positive(), "F at 1 AU (eq. 29)"},
       {"earth_rotation_period_s", "earth_rotation_rate_rad_s", &P::earth_rotation_rate_rad_s,
        units::periodToRate(), Bounds::positive(), "sidereal day (the member is 2 pi / it)"},
       {"igrf_degree", "igrf_degree", &P::igrf_degree, Bounds::integers(1, kIgrfMaxDegree),
        "spherical-harmonic degree of the field"},
       {"igrf_reference_radius_km", "igrf_reference_radius_m", &P::igrf_reference_radius_m,
        units::km(), Bounds::positive(), "reference radius of the coefficients"},
       {"gust_max_speed_km_h", "gust_max_speed_m_s", &P::gust_max_speed_m_s, units::kmPerH(),
        Bounds::nonNegative(), "gust magnitude ~ U[0, max]"},
       {"gust_period_s", "gust_period_s", &P::gust_period_s, units::si("s"), Bounds::positive(),
        "a new gust every period"}}};
  return table;
}

void validate(const EnvironmentParams& p) {
  validate(p.sun);
  validateFields(environmentParamTable(), p);
}

EnvironmentParams loadEnvironmentParams(const ParamReader& r, double earth_radius_m) {
  EnvironmentParams p;
  p.sun = loadSunParams(r, earth_radius_m);
  loadFields(r, environmentParamTable(), p);
  p.igrf_file = r.filePath("igrf_file");
  std::string list;
  for (const std::string& t : r.textList("torques")) list += (list.empty() ? "" : ",") + t;
  try {
    p.torques = list.empty() ? TorqueSet::none() : TorqueSet::parse(list);
  } catch (const std::invalid_argument& e) {
    r.fail("torques", e.what());
  }
  return p;
}

EnvironmentSample blend(const EnvironmentSample& a, const EnvironmentSample& b, double f) {
  EnvironmentSample e = a;
  const double g = 1.0 - f;
  e.t_s = g * a.t_s + f * b.t_s;
  e.orbit.r_N = g * a.orbit.r_N + f * b.orbit.r_N;
  e.orbit.v_N = g * a.orbit.v_N + f * b.orbit.v_N;
  e.orbit.radius_m = e.orbit.r_N.norm();
  e.sun_dir_N = (g * a.sun_dir_N + f * b.sun_dir_N).normalized();
  e.density_kg_m3 = g * a.density_kg_m3 + f * b.density_kg_m3;
  e.v_air_N = g * a.v_air_N + f * b.v_air_N;
  e.b_N_T = g * a.b_N_T + f * b.b_N_T;
  e.srp_pressure_N_m2 = g * a.srp_pressure_N_m2 + f * b.srp_pressure_N_m2;
  e.lit_fraction = g * a.lit_fraction + f * b.lit_fraction;
  return e;
}

Environment::Environment(const EnvironmentParams& p, const OrbitParams& orbit,
                         const MissionClock& clock, ExponentialAtmosphere atmosphere,
                         IgrfModel igrf, std::uint64_t run_seed)
    : p_(p),
      orbit_(orbit),
      clock_(clock),
      sun_(p.sun, clock),
      atmosphere_(std::move(atmosphere)),
      igrf_(std::move(igrf)),
      earth_radius_m_(orbit.earth_radius_m),
      gust_seed_(stableHash("gust") ^ splitmix64(run_seed)) {
  validate(p);
  if (p.igrf_degree > igrf_.maxDegree()) {
    throw std::invalid_argument("environment: igrf_degree outside the coefficients file");
  }
}

Vec3 Environment::gust_N(double t_s) const {
  if (!(p_.gust_max_speed_m_s > 0.0)) return Vec3::Zero();
  const auto k = static_cast<std::int64_t>(std::floor(t_s / p_.gust_period_s));
  const std::uint64_t base = splitmix64(gust_seed_ + static_cast<std::uint64_t>(k));
  const double z = 2.0 * unit(splitmix64(base ^ 1)) - 1.0;  // uniform on the sphere
  const double phi = kTwoPi * unit(splitmix64(base ^ 2));
  const double speed = p_.gust_max_speed_m_s * unit(splitmix64(base ^ 3));
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return speed * Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

Vec3 Environment::magneticField_N(const Vec3& r_N, double t_s, double gmst_rad) const {
  const Mat3 A_EN_ = A_EN(gmst_rad);
  const IgrfCoefficients c = igrf_.coefficientsAt(clock_.decimalYear(t_s), p_.igrf_degree);
  return A_EN_.transpose() * igrf_.fieldEcef(c, A_EN_ * r_N);
}

EnvironmentSample Environment::sample(double t_s) {
  EnvironmentSample e;
  e.t_s = t_s;
  e.orbit = orbit_.at(t_s);
  e.altitude_m = e.orbit.radius_m - earth_radius_m_;
  e.gmst_rad = clock_.gmstRad(t_s);
  const Vec3 sun_N = sun_.position_N(t_s);
  e.sun_distance_m = sun_N.norm();
  e.sun_dir_N = sun_N / e.sun_distance_m;
  e.lit_fraction = sun_.litFraction(e.orbit.r_N, sun_N);
  e.density_kg_m3 = atmosphere_.density_kg_m3(e.altitude_m);
  e.gust_N = gust_N(t_s);
  const Vec3 w_E(0.0, 0.0, p_.earth_rotation_rate_rad_s);
  e.v_air_N = w_E.cross(e.orbit.r_N) + e.gust_N;
  e.b_N_T = magneticField_N(e.orbit.r_N, t_s, e.gmst_rad);
  const double au_over_d = kAstronomicalUnit_m / e.sun_distance_m;
  e.srp_pressure_N_m2 =
      p_.solar_flux_W_m2 / kSpeedOfLight_m_s * au_over_d * au_over_d * e.lit_fraction;
  return e;
}

DisturbanceTorques Environment::torques(const EnvironmentSample& e, const Spacecraft& sc,
                                        const Mat3& A_BN, const Vec3& dipole_B,
                                        const TorqueSet& which) const {
  DisturbanceTorques d;
  if (which.gravity_gradient) {
    d.gg_B = gravityGradientTorque(orbit_.mu_m3_s2(), A_BN * e.orbit.r_N, sc.inertia_B);
  }
  if (which.drag) d.ad_B = dragTorque(sc, e.density_kg_m3, A_BN * (e.orbit.v_N - e.v_air_N));
  if (which.magnetic) d.mf_B = magneticTorque(dipole_B, A_BN * e.b_N_T);
  if (which.srp) d.srp_B = srpTorque(sc, e.srp_pressure_N_m2, A_BN * e.sun_dir_N);
  return d;
}

}  // namespace adcs
