// The plant side of a scenario, loaded from the configuration in one place: the mission
// clock and initial conditions, the orbit, the environment and the spacecraft hardware.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "cubesat_adcs/core/config/param_source.h"
#include "cubesat_adcs/core/dynamics/truth_dynamics.h"
#include "cubesat_adcs/core/environment/environment.h"
#include "cubesat_adcs/core/faults/faults.h"
#include "cubesat_adcs/core/spacecraft/actuators.h"
#include "cubesat_adcs/core/spacecraft/spacecraft.h"

namespace adcs {

struct MissionParams {
  std::string epoch_utc;
  double control_period_s = 0.1;
  int physics_substeps = 1;
  std::uint64_t seed = 1;
  double duration_s = 0.0;  ///< 0 means: the detumble phases plus two orbits
  Vec3 initial_omega_BN_B = Vec3::Zero();
  Mat3 initial_A_BN = Mat3::Identity();
  Vec4 initial_h_rw_Nms = Vec4::Zero();
  double realtime_factor = 0.0;    ///< 0: lockstep, as fast as possible; r > 0: r x wall clock
  double command_timeout_s = 5.0;  ///< wall-clock wait for a tick's command [s]
  FaultSchedule faults;            ///< injected faults (optional key mission/faults)
};

/// Load "mission/..." (config/mission.yaml).
MissionParams loadMissionParams(const ParamReader& mission);

struct PlantConfig {
  MissionParams mission;
  OrbitParams orbit;
  EnvironmentParams environment;
  std::shared_ptr<const ExponentialAtmosphere> atmosphere;
  Spacecraft spacecraft;
  JetSet jets;
  WheelSet wheels;
};

/// Load and validate the whole plant configuration; throws ConfigError naming the key.
PlantConfig loadPlantConfig(const ParamSource& source);

/// Build the environment (reads the IGRF coefficients file). Throws ConfigError naming the
/// file when it cannot be parsed.
std::unique_ptr<Environment> makeEnvironment(const PlantConfig& config);

}  // namespace adcs
