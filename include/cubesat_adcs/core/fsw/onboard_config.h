// What the flight software believes about its spacecraft, orbit and sensors, and its own
// tuning: the nominal configuration with the "onboard/" overrides on top (sideView), never
// the plant's "plant/" ones. A dispersed run changes the truth; this stays nominal, as the
// on-board software of a real spacecraft would.
#pragma once

#include <string>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/sensor_params.h"
#include "cubesat_adcs/core/common/spacecraft.h"
#include "cubesat_adcs/core/common/sun.h"
#include "cubesat_adcs/core/fsw/allocator.h"
#include "cubesat_adcs/core/fsw/control_laws.h"
#include "cubesat_adcs/core/fsw/estimator.h"
#include "cubesat_adcs/core/fsw/fault_detection.h"
#include "cubesat_adcs/core/fsw/mode_machine.h"

namespace adcs {

struct OnboardConfig {
  std::string epoch_utc;           ///< mission/epoch_utc: the on-board clock's epoch (UTC)
  double control_period_s = 0.1;   ///< mission/control_period_s [s]
  Spacecraft spacecraft;           ///< on-board mass properties (inertia, CoM) and surfaces
  JetSet jets;                     ///< on-board jet geometry (torques about the believed CoM)
  WheelSet wheels;                 ///< on-board wheel geometry and limits
  OrbitParams orbit;               ///< on-board orbit elements (the guidance propagates them)
  SunParams sun;                   ///< on-board Sun and shadow model
  GyroParams gyro;                 ///< gyro datasheet (noise densities, rate)
  StarTrackerParams star_tracker;  ///< star-tracker datasheet (accuracy, alignment)
  EstimatorParams estimator;
  ControlParams control;
  ModeParams modes;
  AllocationParams allocation;
  FaultDetectionParams fault_detection;
};

/// Load and validate from the flight software's view of `config`
/// (sideView(config, ConfigSide::kOnboard)); throws ConfigError naming the key.
OnboardConfig loadOnboardConfig(const MapParamSource& config);

}  // namespace adcs
