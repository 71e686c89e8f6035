// Three-axis rate gyro model (STIM300), report section 5.1 eq. (7), docs/model.md "Sensors":
// w_gyro = w + n + b, n white with sigma = ARW / sqrt(t_s) per axis, b a random walk
// b_{k+1} = b_k + RRW sqrt(t_s) eta started from b(0).
#pragma once

#include <cstdint>

#include "cubesat_adcs/core/common/random.h"
#include "cubesat_adcs/core/common/sensor_params.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Sampled gyro. Each call of sample() is one sample period t_s = 1 / sample_rate_hz.
class GyroModel {
 public:
  /// Throws std::invalid_argument naming the field on a rate outside [1, 2000] Hz, negative
  /// or non-finite noise densities, or a non-finite initial bias. Draws come from
  /// makeGenerator(run_seed, "gyro").
  GyroModel(const GyroParams& params, std::uint64_t run_seed);

  /// One measurement of the true rate omega_BN_B [rad/s], BODY; then the bias takes one
  /// random-walk step. Throws std::invalid_argument on a non-finite rate.
  Vec3 sample(const Vec3& omega_BN_B_true);

  /// Bias b that the next sample will carry [rad/s], BODY.
  Vec3 bias_rad_s() const { return bias_rad_s_; }

  /// Sample period t_s [s].
  double samplePeriod_s() const { return sample_period_s_; }

  /// Fault hook: add a step to the bias from the next sample on [rad/s].
  void addBiasStep(const Vec3& delta_bias_rad_s);

  const GyroParams& params() const { return params_; }

 private:
  GyroParams params_;
  double sample_period_s_;
  double white_sigma_rad_s_;      ///< ARW / sqrt(t_s)
  double bias_step_sigma_rad_s_;  ///< RRW sqrt(t_s)
  Vec3 bias_rad_s_;
  NormalSource normal_;
};

}  // namespace adcs
