#include "cubesat_adcs/core/common/sensor_params.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {

/// Tolerance of the rotation check on A_BS.
constexpr double kRotationTolerance = 1e-9;

/// The full field of view [deg] -> its half-angle [rad].
Unit fullAngleToHalf() {
  return {"deg (full angle)", [](double v) { return 0.5 * v * kDegToRad; },
          [](double v) { return 2.0 * v / kDegToRad; }};
}

}  // namespace

const ParamTable<GyroParams>& gyroParamTable() {
  using P = GyroParams;
  static const ParamTable<P> table{
      "GyroParams",
      {{"sample_rate_hz", "sample_rate_hz", &P::sample_rate_hz, units::si("Hz"),
        Bounds::closed(kGyroMinSampleRate_hz, kGyroMaxSampleRate_hz), "1 / t_s"},
       {"arw_deg_sqrt_h", "arw_rad_sqrt_s", &P::arw_rad_sqrt_s, units::degSqrtH(),
        Bounds::nonNegative(), "angle random walk"},
       {"rrw_deg_h_sqrt_h", "rrw_rad_s_sqrt_s", &P::rrw_rad_s_sqrt_s, units::degPerHSqrtH(),
        Bounds::nonNegative(), "rate random walk"}}};
  return table;
}

void validate(const GyroParams& p) {
  validateFields(gyroParamTable(), p);
  if (!p.initial_bias_rad_s.allFinite()) {
    throw std::invalid_argument("GyroParams.initial_bias_rad_s: must be finite");
  }
}

GyroParams loadGyroParams(const ParamReader& sensors) {
  const ParamReader r = sensors.sub("gyro");
  GyroParams p;
  loadFields(r, gyroParamTable(), p);
  p.initial_bias_rad_s = r.vec3("initial_bias_deg_h") * (kDegToRad / kSecondsPerHour);
  return p;
}

const ParamTable<StarTrackerParams>& starTrackerParamTable() {
  using P = StarTrackerParams;
  // Half-angles below 180 deg: at 180 deg the exclusion would cover the whole sky.
  static const ParamTable<P> table{
      "StarTrackerParams",
      {{"rate_hz", "rate_hz", &P::rate_hz, units::si("Hz"),
        Bounds::openClosed(0.0, kStarTrackerMaxRate_hz), "sample rate (report table 5)"},
       {"fov_deg", "fov_half_angle_rad", &P::fov_half_angle_rad, fullAngleToHalf(),
        Bounds::open(0.0, 180.0), "circular field of view (the member is its half-angle)"},
       {"accuracy_deg", "sigma_rad", &P::sigma_rad, units::deg(), Bounds::nonNegative(),
        "1-sigma error angle per axis (eq. 11)"},
       {"sun_exclusion_half_angle_deg", "sun_exclusion_half_angle_rad",
        &P::sun_exclusion_half_angle_rad, units::deg(), Bounds::closedOpen(0.0, 180.0),
        "blinded while the Sun-boresight angle is below"},
       {"earth_limb_margin_deg", "earth_limb_margin_rad", &P::earth_limb_margin_rad, units::deg(),
        Bounds::closedOpen(0.0, 180.0), "margin added to the Earth's angular radius"},
       {nullptr, "earth_radius_m", &P::earth_radius_m, units::si("m"), Bounds::positive(),
        "Earth radius for the limb test (orbit/earth_radius_km)"}}};
  return table;
}

void validate(const StarTrackerParams& p) {
  validateFields(starTrackerParamTable(), p);
  if (!(p.A_BS.allFinite() && isRotation(p.A_BS, kRotationTolerance))) {
    throw std::invalid_argument("StarTrackerParams.A_BS: must be a proper rotation matrix");
  }
}

StarTrackerParams loadStarTrackerParams(const ParamReader& sensors, double earth_radius_m) {
  const ParamReader r = sensors.sub("star_tracker");
  StarTrackerParams p;
  loadFields(r, starTrackerParamTable(), p);
  if (r.integer("stars_per_sample", 1, 1000) != kStarsPerSample) {
    r.fail("stars_per_sample", "must be 3: a measurement carries three stars (report section 5.2)");
  }
  p.A_BS = r.mat3("a_b_s");
  if (!isRotation(p.A_BS, kRotationTolerance)) r.fail("a_b_s", "must be a proper rotation matrix");
  p.earth_limb_exclusion = r.flag("earth_limb_exclusion");
  p.earth_radius_m = earth_radius_m;
  return p;
}

long starTrackerTicksPerSample(const StarTrackerParams& star_tracker, double control_period_s) {
  return std::lround(1.0 / (star_tracker.rate_hz * control_period_s));
}

void checkSensorRates(const ParamReader& sensors, const GyroParams& gyro,
                      const StarTrackerParams& star_tracker, double dt) {
  const double per_tick = gyro.sample_rate_hz * dt;
  if (std::abs(per_tick - std::round(per_tick)) > 1e-9 || std::round(per_tick) < 1.0) {
    sensors.sub("gyro").fail(
        "sample_rate_hz",
        "must be a whole multiple of the control rate 1 / mission/control_period_s");
  }
  const long n = starTrackerTicksPerSample(star_tracker, dt);
  if (n < 1 || std::abs(1.0 / (star_tracker.rate_hz * dt) - static_cast<double>(n)) > 1e-9) {
    sensors.sub("star_tracker")
        .fail("rate_hz",
              "the star tracker samples on whole control ticks: the control rate 1 / "
              "mission/control_period_s must be a whole multiple of it");
  }
}

}  // namespace adcs
