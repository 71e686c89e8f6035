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
  try {
    validate(params);
  } catch (const std::invalid_argument& e) {
    require(false, e.what());
  }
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
