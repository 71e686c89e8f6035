// The whole mission in one process, without ROS: the same core components as the node
// graph, wired in the same tick order (sensors -> estimator -> mode manager -> allocator ->
// truth), from the same configuration. One tick() is one lockstep tick of the graph.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cubesat_adcs/core/allocation/allocator.h"
#include "cubesat_adcs/core/allocation/fault_detection.h"
#include "cubesat_adcs/core/estimation/estimator.h"
#include "cubesat_adcs/core/faults/faults.h"
#include "cubesat_adcs/core/mission/mode_manager.h"
#include "cubesat_adcs/core/mission/scenario.h"
#include "cubesat_adcs/core/sensors/gyro.h"
#include "cubesat_adcs/core/sensors/star_tracker.h"

namespace adcs {

/// Flight-software and sensor configuration (config/{sensors,estimator,control,allocation}.yaml).
struct FlightConfig {
  GyroParams gyro;
  StarTrackerParams star_tracker;
  EstimatorParams estimator;
  ControlParams control;
  ModeParams modes;
  AllocationParams allocation;
  FaultDetectionParams fault_detection;
};

/// Throws ConfigError naming the key.
FlightConfig loadFlightConfig(const ParamSource& source);

/// The run length: mission/duration_s, or when it is 0 the two detumbling phases plus two
/// orbits (the report's scenario).
double missionDuration_s(const MissionParams& mission, const ModeParams& modes,
                         double orbit_period_s);

/// The gyro as the sim side runs it once per control tick: `samples_per_tick` samples of
/// the rate held over the tick, averaged (a decimating IMU output). Throws
/// std::invalid_argument when the gyro rate is not a whole multiple of the tick rate.
class GyroSampler {
 public:
  GyroSampler(const GyroParams& params, std::uint64_t seed, double control_period_s);
  Vec3 sample(const Vec3& omega_BN_B_true);
  GyroModel& model() { return gyro_; }
  int samplesPerTick() const { return samples_per_tick_; }

 private:
  GyroModel gyro_;
  int samples_per_tick_;
};

/// Everything one tick produced, for logging and statistics.
struct TickRecord {
  double t_s = 0.0;
  TruthState truth;                 ///< at t (before the step)
  EnvironmentSample environment;    ///< at t
  DisturbanceTorques disturbances;  ///< at t
  Vec3 omega_gyro_B = Vec3::Zero();
  StarTrackerMeasurement star_tracker;
  AttitudeEstimate estimate;
  TorqueCommand command;
  AllocatorOutput actuators;
  double true_error_angle_rad = 0.0;      ///< truth attitude vs target (NaN without target)
  double estimation_error_rad = 0.0;      ///< estimated vs true attitude (NaN before a fix)
  std::vector<std::string> fault_events;  ///< faults the flight software declared this tick
};

class MissionSimulation {
 public:
  MissionSimulation(const PlantConfig& plant, const FlightConfig& flight, ActuatorConfig actuators,
                    std::uint64_t seed);

  /// One tick at the current time; the truth then advances by the control period.
  TickRecord tick();

  double time_s() const { return truth_state_.t_s; }
  double controlPeriod_s() const { return dt_; }
  const TruthState& truthState() const { return truth_state_; }
  double orbitPeriod_s() const { return environment_->orbit().period_s(); }
  ModeManager& modeManager() { return mode_manager_; }
  StarTrackerModel& starTracker() { return star_tracker_; }
  GyroSampler& gyro() { return gyro_; }

 private:
  double dt_;
  std::unique_ptr<Environment> environment_;
  TruthDynamics truth_;
  TruthState truth_state_;
  GyroSampler gyro_;
  StarTrackerModel star_tracker_;
  AttitudeEstimator estimator_;
  ModeManager mode_manager_;
  Allocator allocator_;
  AllocatorFdir fdir_;
  FaultSchedule faults_;
  Vec3 last_T_p_B_ = Vec3::Zero();
  long tick_index_ = 0;
};

}  // namespace adcs
