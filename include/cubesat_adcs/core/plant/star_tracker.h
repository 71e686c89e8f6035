// Star tracker model (Terma T1), report section 5.2 eqs. (8)-(11), docs/model.md "Sensors".
// No catalogue: each sample draws random stars inside the field of view, returns their
// exact inertial directions v_N (the "catalogue") and their noisy BODY directions s_B.
#pragma once

#include <array>
#include <cstdint>

#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/random.h"
#include "cubesat_adcs/core/common/sensor_params.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

class StarTrackerModel {
 public:
  /// Throws std::invalid_argument naming the field on non-physical parameters (A_BS not a
  /// rotation, angles out of range, negative sigma). Draws come from
  /// makeGenerator(run_seed, "star_tracker").
  StarTrackerModel(const StarTrackerParams& params, std::uint64_t run_seed);

  /// One sample with the TRUE attitude A_BN, the Sun direction sun_dir_N (ECI, any
  /// non-zero length) and the spacecraft position r_N_m (ECI [m], outside the Earth).
  /// The random draws are the same whether or not the sample turns out valid.
  StarTrackerMeasurement measure(const Mat3& A_BN_true, const Vec3& sun_dir_N, const Vec3& r_N_m);

  /// Fault hook: while set, every sample is invalid.
  void setBlackout(bool blackout) { blackout_ = blackout; }
  bool blackout() const { return blackout_; }

  /// Boresight (sensor +x) in BODY axes: A_BS [1, 0, 0]^T.
  Vec3 boresight_B() const { return params_.A_BS.col(0); }

  double samplePeriod_s() const { return 1.0 / params_.rate_hz; }
  const StarTrackerParams& params() const { return params_; }

 private:
  StarTrackerParams params_;
  NormalSource random_;
  bool blackout_ = false;
};

}  // namespace adcs
