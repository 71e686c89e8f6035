#include "cubesat_adcs/core/mission/scenario.h"

#include <stdexcept>

#include "cubesat_adcs/core/frames/rotations.h"
#include "cubesat_adcs/core/time/epoch.h"

namespace adcs {

MissionParams loadMissionParams(const ParamReader& r) {
  MissionParams p;
  p.epoch_utc = r.text("epoch_utc");
  try {
    parseIso8601(p.epoch_utc);
  } catch (const std::invalid_argument& e) {
    r.fail("epoch_utc", e.what());
  }
  p.control_period_s = r.inRange("control_period_s", 1e-4, 10.0);
  p.physics_substeps = r.integer("physics_substeps", 1, 1000);
  p.seed = static_cast<std::uint64_t>(r.integer("seed", 0, 2147483647));
  p.duration_s = r.nonNegative("duration_s");
  p.initial_omega_BN_B = r.vec3("initial_rate_deg_s") * kDegToRad;
  p.initial_A_BN = r.mat3("initial_attitude_A_BN");
  if (!isRotation(p.initial_A_BN, 1e-6)) {
    r.fail("initial_attitude_A_BN", "must be a proper rotation matrix (orthonormal, det +1)");
  }
  const auto h = r.numbers("initial_wheel_momentum_nms", 4);
  p.initial_h_rw_Nms = Vec4(h[0], h[1], h[2], h[3]);
  p.realtime_factor = r.inRange("realtime_factor", 0.0, 1e6);
  p.command_timeout_s = r.inRange("command_timeout_s", 1e-3, 3600.0);
  p.faults = loadFaultSchedule(r);
  return p;
}

PlantConfig loadPlantConfig(const ParamSource& source) {
  PlantConfig c;
  c.mission = loadMissionParams(ParamReader(source, "mission"));
  c.orbit = loadOrbitParams(ParamReader(source, "orbit"));
  try {
    KeplerOrbit check(c.orbit);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("orbit: ") + e.what());
  }
  const ParamReader env(source, "environment");
  c.environment = loadEnvironmentParams(env, c.orbit.earth_radius_m);
  c.atmosphere = std::make_shared<const ExponentialAtmosphere>(loadAtmosphere(env.sub("atmosphere")));
  c.spacecraft = loadSpacecraft(ParamReader(source, "spacecraft"));
  const ParamReader act(source, "actuators");
  c.jets = loadJetSet(act, c.spacecraft.com_G);
  c.wheels = loadWheelSet(act);
  return c;
}

std::unique_ptr<Environment> makeEnvironment(const PlantConfig& c) {
  IgrfModel igrf =
      IgrfModel::fromFile(c.environment.igrf_file, c.environment.igrf_reference_radius_m);
  return std::make_unique<Environment>(c.environment, c.orbit,
                                       MissionClock::fromIso8601(c.mission.epoch_utc),
                                       *c.atmosphere, std::move(igrf), c.mission.seed);
}

}  // namespace adcs
