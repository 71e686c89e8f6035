// Datasheet values of the attitude sensors (STIM300 rate gyro, Terma T1 star tracker), in
// SI units: what the sensor models of the plant simulate and what the flight software
// knows about its sensors (noise densities for the filter). Loaded from config/sensors.yaml
// (docs/model.md "Sensors").
#pragma once

#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Datasheet sample-rate range of the STIM300 (reference report table 4: "up to 2000 Hz");
/// the lower end keeps the sample period at most 1 s.
constexpr double kGyroMinSampleRate_hz = 1.0;
constexpr double kGyroMaxSampleRate_hz = 2000.0;
/// Datasheet rate limit of the Terma T1 (reference report table 5: "up to 10 Hz").
constexpr double kStarTrackerMaxRate_hz = 10.0;

/// Gyro parameters in SI units (the loader converts from the datasheet units).
struct GyroParams {
  double sample_rate_hz = 0.0;             ///< 1 / t_s, accepted range [1, 2000] Hz
  double arw_rad_sqrt_s = 0.0;             ///< angle random walk [rad/sqrt(s)]
  double rrw_rad_s_sqrt_s = 0.0;           ///< rate random walk [rad/s/sqrt(s)]
  Vec3 initial_bias_rad_s = Vec3::Zero();  ///< b(0), BODY [rad/s]
};

/// The numeric fields' keys under sensors/gyro, units and bounds.
const ParamTable<GyroParams>& gyroParamTable();
/// Throws std::invalid_argument naming the field (gyroParamTable; a finite initial bias).
void validate(const GyroParams& params);

/// Load "sensors/gyro/..." (config/sensors.yaml): the reader is positioned at "sensors".
/// Units are converted here; errors name the key.
GyroParams loadGyroParams(const ParamReader& sensors);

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

/// The numeric fields' keys under sensors/star_tracker, units and bounds.
const ParamTable<StarTrackerParams>& starTrackerParamTable();
/// Throws std::invalid_argument naming the field (starTrackerParamTable, A_BS a rotation, a
/// positive Earth radius).
void validate(const StarTrackerParams& params);

/// Load "sensors/star_tracker/..." (config/sensors.yaml): the reader is positioned at
/// "sensors". Units are converted here; errors name the key. earth_radius_m [m] is the
/// orbit's Earth radius (OrbitParams::earth_radius_m, config/orbit.yaml).
StarTrackerParams loadStarTrackerParams(const ParamReader& sensors, double earth_radius_m);

/// Both sides run the sensors on the lockstep tick of control_period_s [s]: the gyro a whole
/// number of samples per tick (averaged into one output), the star tracker exactly once.
/// Throws ConfigError naming sensors/gyro/sample_rate_hz or sensors/star_tracker/rate_hz.
/// Control ticks per star-tracker sample, round(1 / (rate_hz * control_period_s)); 1 at the
/// default rates. checkSensorRates refuses rates for which it is not a whole number >= 1.
long starTrackerTicksPerSample(const StarTrackerParams& star_tracker, double control_period_s);

void checkSensorRates(const ParamReader& sensors, const GyroParams& gyro,
                      const StarTrackerParams& star_tracker, double control_period_s);

}  // namespace adcs
