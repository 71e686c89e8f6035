#include "cubesat_adcs/core/plant/plant_config.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/common/shared_config.h"

namespace adcs {

namespace {
/// Tolerance of the rotation check on the initial attitude.
constexpr double kInitialAttitudeTolerance = 1e-6;
/// The largest ROS integer parameter (int32).
constexpr double kMaxRosInteger = 2147483647.0;
}  // namespace

const ParamTable<MissionParams>& missionParamTable() {
  using P = MissionParams;
  static const ParamTable<P> table{
      "MissionParams",
      {{"physics_substeps", "physics_substeps", &P::physics_substeps, Bounds::integers(1, 1000),
        "truth integration steps per control tick"},
       {"duration_s", "duration_s", &P::duration_s, units::si("s"), Bounds::nonNegative(),
        "simulated time; 0: the default length"},
       {"default_duration/detumble_s", "default_detumble_s", &P::default_detumble_s, units::si("s"),
        Bounds::nonNegative(), "detumbling allowance of the default length"},
       {"default_duration/orbits", "default_orbits", &P::default_orbits, units::si("-"),
        Bounds::nonNegative(), "orbits after it in the default length"},
       {"realtime_factor", "realtime_factor", &P::realtime_factor, units::si("-"),
        Bounds::closed(0.0, 1e6), "0: lockstep; r > 0: r x wall clock"},
       {"command_timeout_s", "command_timeout_s", &P::command_timeout_s, units::si("s"),
        Bounds::closed(1e-3, 3600.0), "wall-clock wait for a tick's command"},
       {"fsw_lost_timeout_s", "fsw_lost_timeout_s", &P::fsw_lost_timeout_s, units::si("s"),
        Bounds::closed(0.0, 86400.0), "no accepted command this long: abort; 0: never"},
       {"pacing_jitter_limit_us", "pacing_jitter_limit_s", &P::pacing_jitter_limit_s, units::us(),
        Bounds::closed(1.0, 1e7), "a tick starting later than this is late"},
       {"pacing_late_command_limit", "pacing_late_command_limit", &P::pacing_late_command_limit,
        Bounds::integers(0, kMaxRosInteger), "more late commands than this: degraded"},
       {"pacing_spin_us", "pacing_spin_s", &P::pacing_spin_s, units::us(), Bounds::closed(0.0, 1e5),
        "spin on the clock for the last part of a wait"},
       {"record_window_ticks", "record_window_ticks", &P::record_window_ticks,
        Bounds::integers(1, kMaxRecordWindowTicks), "the truth's lead on the bag"},
       {"record_timeout_s", "record_timeout_s", &P::record_timeout_s, units::si("s"),
        Bounds::closed(1.0, 3600.0), "the recorder silent this long: abort"}},
      {{"initial_rate_deg_s", "initial_omega_BN_B", &P::initial_omega_BN_B, units::degPerS(),
        Bounds::any(), "w_BN(0), BODY"}}};
  return table;
}

void validate(const MissionParams& p) {
  validateFields(missionParamTable(), p);
  if (!(p.initial_A_BN.allFinite() && isRotation(p.initial_A_BN, kInitialAttitudeTolerance))) {
    throw std::invalid_argument("MissionParams.initial_A_BN: must be a proper rotation matrix");
  }
  if (!p.initial_h_rw_Nms.allFinite()) {
    throw std::invalid_argument("MissionParams.initial_h_rw_Nms: must be finite");
  }
}

MissionParams loadMissionParams(const ParamReader& r) {
  MissionParams p;
  loadFields(r, missionParamTable(), p);
  p.seed = static_cast<std::uint64_t>(r.integer("seed", 0, static_cast<int>(kMaxRosInteger)));
  p.initial_A_BN = r.mat3("initial_attitude_A_BN");
  if (!isRotation(p.initial_A_BN, kInitialAttitudeTolerance)) {
    r.fail("initial_attitude_A_BN", "must be a proper rotation matrix (orthonormal, det +1)");
  }
  const auto h = r.numbers("initial_wheel_momentum_nms", 4);
  p.initial_h_rw_Nms = Vec4(h[0], h[1], h[2], h[3]);
  p.faults = loadFaultSchedule(r);
  return p;
}

double PlantConfig::orbitPeriod_s() const { return KeplerOrbit(orbit).period_s(); }

double PlantConfig::duration_s() const {
  if (mission.duration_s > 0.0) return mission.duration_s;
  return mission.default_detumble_s + mission.default_orbits * orbitPeriod_s();
}

long PlantConfig::ticks() const { return std::lround(duration_s() / control_period_s); }

PlantConfig loadPlantConfig(const MapParamSource& config) {
  const MapParamSource source = sideView(config, ConfigSide::kPlant);
  PlantConfig c;
  static_cast<SharedConfig&>(c) = loadSharedConfig(source);
  const ParamReader mission(source, "mission");
  c.mission = loadMissionParams(mission);
  const ParamReader env(source, "environment");
  c.environment = loadEnvironmentParams(env, c.orbit.earth_radius_m);
  c.atmosphere =
      std::make_shared<const ExponentialAtmosphere>(loadAtmosphere(env.sub("atmosphere")));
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
                                       MissionClock::fromIso8601(c.epoch_utc), *c.atmosphere,
                                       std::move(igrf), c.mission.seed);
}

}  // namespace adcs
