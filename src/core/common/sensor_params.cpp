#include "cubesat_adcs/core/common/sensor_params.h"

#include <cmath>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

GyroParams loadGyroParams(const ParamReader& sensors) {
  const ParamReader r = sensors.sub("gyro");
  GyroParams p;
  p.sample_rate_hz = r.inRange("sample_rate_hz", kGyroMinSampleRate_hz, kGyroMaxSampleRate_hz);
  // deg/sqrt(h) -> rad/sqrt(s): 1/sqrt(h) = 1/sqrt(3600 s).
  p.arw_rad_sqrt_s = r.nonNegative("arw_deg_sqrt_h") * kDegToRad / std::sqrt(kSecondsPerHour);
  // deg/h/sqrt(h) -> rad/s/sqrt(s).
  p.rrw_rad_s_sqrt_s = r.nonNegative("rrw_deg_h_sqrt_h") * kDegToRad /
                       (kSecondsPerHour * std::sqrt(kSecondsPerHour));
  p.initial_bias_rad_s = r.vec3("initial_bias_deg_h") * (kDegToRad / kSecondsPerHour);
  return p;
}

StarTrackerParams loadStarTrackerParams(const ParamReader& sensors, double earth_radius_m) {
  const ParamReader r = sensors.sub("star_tracker");
  StarTrackerParams p;
  p.rate_hz = r.positive("rate_hz");
  if (p.rate_hz > kStarTrackerMaxRate_hz)
    r.fail("rate_hz", "must not exceed 10 Hz (report table 5)");
  if (r.integer("stars_per_sample", 1, 1000) != kStarsPerSample) {
    r.fail("stars_per_sample", "must be 3: a measurement carries three stars (report section 5.2)");
  }
  p.fov_half_angle_rad = 0.5 * r.inRange("fov_deg", 0.0, 180.0) * kDegToRad;
  if (!(p.fov_half_angle_rad > 0.0) || !(p.fov_half_angle_rad < 0.5 * kPi)) {
    r.fail("fov_deg", "must be in (0, 180) deg");
  }
  p.sigma_rad = r.nonNegative("accuracy_deg") * kDegToRad;
  p.A_BS = r.mat3("a_b_s");
  if (!isRotation(p.A_BS, 1e-9)) r.fail("a_b_s", "must be a proper rotation matrix");
  p.sun_exclusion_half_angle_rad =
      r.inRange("sun_exclusion_half_angle_deg", 0.0, 179.0) * kDegToRad;
  p.earth_limb_exclusion = r.flag("earth_limb_exclusion");
  p.earth_limb_margin_rad = r.inRange("earth_limb_margin_deg", 0.0, 179.0) * kDegToRad;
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
