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
#include "cubesat_adcs/core/common/shared_config.h"
#include "cubesat_adcs/core/common/spacecraft.h"
#include "cubesat_adcs/core/common/sun.h"
#include "cubesat_adcs/core/fsw/allocator.h"
#include "cubesat_adcs/core/fsw/control_laws.h"
#include "cubesat_adcs/core/fsw/estimator.h"
#include "cubesat_adcs/core/fsw/fault_detection.h"
#include "cubesat_adcs/core/fsw/mode_machine.h"

namespace adcs {

/// The shared keys (SharedConfig) as the flight software believes them: the on-board clock's
/// epoch and tick, mass properties and surfaces, jet geometry (torques about the believed
/// CoM), wheel geometry and limits, orbit elements (the guidance propagates them) and the
/// sensor datasheets; and the flight software's own tuning.
struct OnboardConfig : SharedConfig {
  SunParams sun;  ///< on-board Sun and shadow model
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
