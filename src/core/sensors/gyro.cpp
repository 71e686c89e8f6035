#include "cubesat_adcs/core/sensors/gyro.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace adcs {

namespace {

/// Datasheet sample-rate range of the STIM300 (report table 4: "up to 2000 Hz"); the
/// lower end keeps t_s at most 1 s.
constexpr double kMinSampleRate_hz = 1.0;
constexpr double kMaxSampleRate_hz = 2000.0;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("GyroModel: " + what);
}

Vec3 draw3(NormalSource& normal) {
  const double x = normal.normal();
  const double y = normal.normal();
  const double z = normal.normal();
  return Vec3(x, y, z);
}

}  // namespace

GyroModel::GyroModel(const GyroParams& params, std::uint64_t run_seed)
    : params_(params), normal_(makeGenerator(run_seed, "gyro")) {
  require(std::isfinite(params.sample_rate_hz) && params.sample_rate_hz >= kMinSampleRate_hz &&
              params.sample_rate_hz <= kMaxSampleRate_hz,
          "sample_rate_hz must be in [1, 2000] Hz, got " + std::to_string(params.sample_rate_hz));
  require(std::isfinite(params.arw_rad_sqrt_s) && params.arw_rad_sqrt_s >= 0.0,
          "arw_rad_sqrt_s must be finite and not negative");
  require(std::isfinite(params.rrw_rad_s_sqrt_s) && params.rrw_rad_s_sqrt_s >= 0.0,
          "rrw_rad_s_sqrt_s must be finite and not negative");
  require(params.initial_bias_rad_s.allFinite(), "initial_bias_rad_s must be finite");
  sample_period_s_ = 1.0 / params.sample_rate_hz;
  white_sigma_rad_s_ = params.arw_rad_sqrt_s / std::sqrt(sample_period_s_);
  bias_step_sigma_rad_s_ = params.rrw_rad_s_sqrt_s * std::sqrt(sample_period_s_);
  bias_rad_s_ = params.initial_bias_rad_s;
}

Vec3 GyroModel::sample(const Vec3& omega_BN_B_true) {
  require(omega_BN_B_true.allFinite(), "omega_BN_B_true must be finite");
  const Vec3 noise = white_sigma_rad_s_ * draw3(normal_);
  const Vec3 measured = omega_BN_B_true + noise + bias_rad_s_;
  bias_rad_s_ += bias_step_sigma_rad_s_ * draw3(normal_);
  return measured;
}

void GyroModel::addBiasStep(const Vec3& delta_bias_rad_s) {
  require(delta_bias_rad_s.allFinite(), "delta_bias_rad_s must be finite");
  bias_rad_s_ += delta_bias_rad_s;
}

GyroParams loadGyroParams(const ParamReader& sensors) {
  const ParamReader r = sensors.sub("gyro");
  GyroParams p;
  p.sample_rate_hz = r.inRange("sample_rate_hz", kMinSampleRate_hz, kMaxSampleRate_hz);
  // deg/sqrt(h) -> rad/sqrt(s): 1/sqrt(h) = 1/sqrt(3600 s).
  p.arw_rad_sqrt_s = r.nonNegative("arw_deg_sqrt_h") * kDegToRad / std::sqrt(kSecondsPerHour);
  // deg/h/sqrt(h) -> rad/s/sqrt(s).
  p.rrw_rad_s_sqrt_s = r.nonNegative("rrw_deg_h_sqrt_h") * kDegToRad /
                       (kSecondsPerHour * std::sqrt(kSecondsPerHour));
  p.initial_bias_rad_s = r.vec3("initial_bias_deg_h") * (kDegToRad / kSecondsPerHour);
  return p;
}

}  // namespace adcs
