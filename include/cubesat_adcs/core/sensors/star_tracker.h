// Star tracker model (Terma T1), report section 5.2 eqs. (8)-(11), DECISIONS "Sensors".
// No catalogue: each sample draws random stars inside the field of view, returns their
// exact inertial directions v_N (the "catalogue") and their noisy BODY directions s_B.
#pragma once

#include <array>
#include <cstdint>

#include "cubesat_adcs/core/config/param_source.h"
#include "cubesat_adcs/core/random.h"
#include "cubesat_adcs/core/types.h"

namespace adcs {

/// Number of stars in one measurement (report section 5.2: three stars per sample).
constexpr int kStarsPerSample = 3;

/// Star tracker parameters in SI units.
struct StarTrackerParams {
  double rate_hz = 0.0;                       ///< sample rate, (0, 10] Hz (report table 5)
  double fov_half_angle_rad = 0.0;            ///< half-angle of the circular FOV, (0, pi/2)
  double sigma_rad = 0.0;                     ///< 1-sigma error angle per axis (eq. 11), >= 0
  Mat3 A_BS = Mat3::Identity();               ///< sensor-to-body DCM (eq. 8), a rotation
  double sun_exclusion_half_angle_rad = 0.0;  ///< blinded while Sun-boresight angle is below
  bool earth_limb_exclusion = false;          ///< also blinded while the Earth is near the FOV
  double earth_limb_margin_rad = 0.0;         ///< margin added to the Earth's angular radius
  double earth_radius_m = 0.0;                ///< Earth radius for the limb test [m]
};

/// One star-tracker sample. When valid is false the star arrays are all zeros: a consumer
/// that ignores the flag gets a degenerate set that solveWahba rejects.
struct StarTrackerMeasurement {
  bool valid = false;         ///< usable: not blinded by the Sun, the Earth or a blackout
  bool sun_in_fov = false;    ///< Sun-boresight angle below the Sun exclusion half-angle
  bool earth_in_fov = false;  ///< boresight-to-Earth-centre angle below asin(R_E/r) + margin
  std::array<Vec3, kStarsPerSample> v_N{};  ///< exact star directions, ECI (eq. 10)
  std::array<Vec3, kStarsPerSample> s_B{};  ///< measured unit star directions, BODY (eq. 11)
};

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

/// Load "sensors/star_tracker/..." (config/sensors.yaml): the reader is positioned at
/// "sensors". Units are converted here; errors name the key. earth_radius_m [m] is the
/// orbit's Earth radius (OrbitParams::earth_radius_m, config/orbit.yaml).
StarTrackerParams loadStarTrackerParams(const ParamReader& sensors, double earth_radius_m);

}  // namespace adcs
