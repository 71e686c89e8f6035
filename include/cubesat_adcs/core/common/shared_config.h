// What both sides load alike, each from its own view of the configuration (sideView): the
// mission clock and tick, the spacecraft and its actuators, the orbit and the sensor
// datasheets. loadPlantConfig and loadOnboardConfig both call loadSharedConfig, so these keys
// are read and validated in one place; the values may still differ between the sides (a
// dispersed run's "plant/..." overrides).
#pragma once

#include <string>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/sensor_params.h"
#include "cubesat_adcs/core/common/spacecraft.h"

namespace adcs {

/// The bounds of mission/control_period_s [s]: the tick of both sides.
inline constexpr double kMinControlPeriod_s = 1e-4;
inline constexpr double kMaxControlPeriod_s = 10.0;

struct SharedConfig {
  std::string epoch_utc;           ///< mission/epoch_utc: t = 0 (UTC, ISO 8601)
  double control_period_s = 0.1;   ///< mission/control_period_s: one lockstep tick [s]
  Spacecraft spacecraft;           ///< spacecraft/...
  JetSet jets;                     ///< actuators/jets/... (torques about spacecraft/com_m)
  WheelSet wheels;                 ///< actuators/wheels/...
  OrbitParams orbit;               ///< orbit/... (a valid Kepler orbit)
  GyroParams gyro;                 ///< sensors/gyro/...
  StarTrackerParams star_tracker;  ///< sensors/star_tracker/... (Earth radius from the orbit)
};

/// Load and validate from one side's view; throws ConfigError naming the key (as written,
/// e.g. plant/spacecraft/mass_kg for an override).
SharedConfig loadSharedConfig(const ParamSource& side_view);

}  // namespace adcs
