// The plant side of a scenario, loaded from the configuration in one place: the mission
// clock and initial conditions, the orbit, the environment, the spacecraft hardware as it
// really is, and the sensor models. It reads the nominal configuration with the "plant/"
// overrides on top (sideView), never the flight software's "onboard/" ones.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/shared_config.h"
#include "cubesat_adcs/core/common/spacecraft.h"
#include "cubesat_adcs/core/plant/environment.h"
#include "cubesat_adcs/core/plant/faults.h"
#include "cubesat_adcs/core/plant/gyro.h"
#include "cubesat_adcs/core/plant/star_tracker.h"

namespace adcs {

/// The largest record window: half the graph's message queues (bridge/names.h kTickQueue,
/// 10,000 messages per connection), so a recorder at the window's end still loses nothing.
inline constexpr int kMaxRecordWindowTicks = 5000;

/// The plant's own keys of "mission/..."; mission/epoch_utc and mission/control_period_s are
/// SharedConfig's.
struct MissionParams {
  int physics_substeps = 1;
  std::uint64_t seed = 1;
  /// Simulated time [s]; 0 means default_detumble_s + default_orbits orbit periods.
  double duration_s = 0.0;
  double default_detumble_s = 2560.0;  ///< detumbling allowance of the default length [s]
  double default_orbits = 2.0;         ///< orbits after it in the default length [-]
  Vec3 initial_omega_BN_B = Vec3::Zero();
  Mat3 initial_A_BN = Mat3::Identity();
  Vec4 initial_h_rw_Nms = Vec4::Zero();
  double realtime_factor = 0.0;    ///< 0: lockstep, as fast as possible; r > 0: r x wall clock
  double command_timeout_s = 5.0;  ///< wall-clock wait for a tick's command [s]
  /// Wall-clock time without an accepted command (held ones go on) after which the truth
  /// aborts: the flight software is lost (its host, its processes or the link) [s]; 0: never
  double fsw_lost_timeout_s = 6.0;
  /// realtime_factor > 0: a tick starting later than this after its paced time is late, and
  /// a p99 start delay above it marks the run degraded [s]
  double pacing_jitter_limit_s = 0.0;
  /// ... as do more than this many commands arriving after their paced tick
  int pacing_late_command_limit = 0;
  /// realtime_factor > 0: the truth sleeps until this long before a tick is due and spins on
  /// the clock for the rest (a wake-up from sleep can be milliseconds late on a VM) [s]
  double pacing_spin_s = 0.0;
  /// Recorded runs (the mission recorder among the required nodes): the truth runs at most
  /// this many ticks ahead of the last tick the bag holds, so no message queue of the graph
  /// can overflow towards the recorder (Lockstep; at most kMaxRecordWindowTicks) [ticks]
  int record_window_ticks = 2000;
  /// ... and aborts the run when the recorder has written nothing for this long while the
  /// truth waits for it [wall s]
  double record_timeout_s = 30.0;
  FaultSchedule faults;  ///< injected faults (optional key mission/faults)
};

/// The plant's own numeric keys of "mission/..." and their bounds (mission/seed, an unsigned
/// 64-bit member, has its own line in loadMissionParams: [0, 2^31 - 1], a ROS integer).
const ParamTable<MissionParams>& missionParamTable();
/// Check every member against missionParamTable() and initial_A_BN a rotation; throws
/// std::invalid_argument "MissionParams.<member> (key <key>): ...".
void validate(const MissionParams& p);

/// Load the plant's own keys of "mission/..." (config/mission.yaml); epoch_utc and
/// control_period_s, which the flight software reads too, are loadSharedConfig's.
MissionParams loadMissionParams(const ParamReader& mission);

/// The shared keys (SharedConfig: clock, spacecraft, actuators, orbit, sensors) as the plant
/// sees them, and the plant's own.
struct PlantConfig : SharedConfig {
  MissionParams mission;
  EnvironmentParams environment;
  std::shared_ptr<const ExponentialAtmosphere> atmosphere;

  /// The run length: mission.duration_s, or the default length when it is 0 [s].
  double duration_s() const;
  /// Number of control ticks of the run.
  long ticks() const;
  /// Orbit period of the configured orbit [s].
  double orbitPeriod_s() const;
};

/// Load and validate the whole plant configuration from the plant's view of `config`
/// (sideView(config, ConfigSide::kPlant)); throws ConfigError naming the key.
PlantConfig loadPlantConfig(const MapParamSource& config);

/// Build the environment (reads the IGRF coefficients file) for the run seed
/// mission.seed. Throws ConfigError naming the file when it cannot be parsed.
std::unique_ptr<Environment> makeEnvironment(const PlantConfig& config);

}  // namespace adcs
