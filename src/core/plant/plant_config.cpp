#include "cubesat_adcs/core/plant/plant_config.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/common/shared_config.h"

namespace adcs {

MissionParams loadMissionParams(const ParamReader& r) {
  MissionParams p;
  p.physics_substeps = r.integer("physics_substeps", 1, 1000);
  p.seed = static_cast<std::uint64_t>(r.integer("seed", 0, 2147483647));
  p.duration_s = r.nonNegative("duration_s");
  p.default_detumble_s = r.nonNegative("default_duration/detumble_s");
  p.default_orbits = r.nonNegative("default_duration/orbits");
  p.initial_omega_BN_B = r.vec3("initial_rate_deg_s") * kDegToRad;
  p.initial_A_BN = r.mat3("initial_attitude_A_BN");
  if (!isRotation(p.initial_A_BN, 1e-6)) {
    r.fail("initial_attitude_A_BN", "must be a proper rotation matrix (orthonormal, det +1)");
  }
  const auto h = r.numbers("initial_wheel_momentum_nms", 4);
  p.initial_h_rw_Nms = Vec4(h[0], h[1], h[2], h[3]);
  p.realtime_factor = r.inRange("realtime_factor", 0.0, 1e6);
  p.command_timeout_s = r.inRange("command_timeout_s", 1e-3, 3600.0);
  p.fsw_lost_timeout_s = r.inRange("fsw_lost_timeout_s", 0.0, 86400.0);
  p.pacing_jitter_limit_s = r.inRange("pacing_jitter_limit_us", 1.0, 1e7) * 1e-6;
  p.pacing_late_command_limit = r.integer("pacing_late_command_limit", 0, 2147483647);
  p.pacing_spin_s = r.inRange("pacing_spin_us", 0.0, 1e5) * 1e-6;
  p.record_window_ticks = r.integer("record_window_ticks", 1, kMaxRecordWindowTicks);
  p.record_timeout_s = r.inRange("record_timeout_s", 1.0, 3600.0);
  p.faults = loadFaultSchedule(r);
  return p;
}

double PlantConfig::orbitPeriod_s() const { return KeplerOrbit(orbit).period_s(); }

double PlantConfig::duration_s() const {
  if (mission.duration_s > 0.0) return mission.duration_s;
  return mission.default_detumble_s + mission.default_orbits * orbitPeriod_s();
}

long PlantConfig::ticks() const { return std::lround(duration_s() / mission.control_period_s); }

PlantConfig loadPlantConfig(const MapParamSource& config) {
  const MapParamSource source = sideView(config, ConfigSide::kPlant);
  PlantConfig c;
  const SharedConfig shared = loadSharedConfig(source);
  const ParamReader mission(source, "mission");
  c.mission = loadMissionParams(mission);
  c.mission.epoch_utc = shared.epoch_utc;
  c.mission.control_period_s = shared.control_period_s;
  c.orbit = shared.orbit;
  const ParamReader env(source, "environment");
  c.environment = loadEnvironmentParams(env, c.orbit.earth_radius_m);
  c.atmosphere =
      std::make_shared<const ExponentialAtmosphere>(loadAtmosphere(env.sub("atmosphere")));
  c.spacecraft = shared.spacecraft;
  c.jets = shared.jets;
  c.wheels = shared.wheels;
  c.gyro = shared.gyro;
  c.star_tracker = shared.star_tracker;
  if (c.mission.initial_h_rw_Nms.cwiseAbs().maxCoeff() > c.wheels.max_momentum_Nms) {
    mission.fail("initial_wheel_momentum_nms",
                 "every |h_i| must be within the wheel momentum limit "
                 "actuators/wheels/max_momentum_nms = " +
                     std::to_string(c.wheels.max_momentum_Nms) + " N m s");
  }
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
