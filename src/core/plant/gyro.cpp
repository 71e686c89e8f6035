#include "cubesat_adcs/core/plant/gyro.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace adcs {

namespace {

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
  require(std::isfinite(params.sample_rate_hz) && params.sample_rate_hz >= kGyroMinSampleRate_hz &&
              params.sample_rate_hz <= kGyroMaxSampleRate_hz,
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

}  // namespace adcs
