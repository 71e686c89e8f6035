// The whole mission in one process, without ROS: the stages of the plant
// (core/plant/stages.h) and of the flight software (core/fsw/stages.h) chained in the
// graph's tick order, from the same configuration. One tick() is one lockstep tick of the
// graph; each stage is the one its node calls, so the two runners share every line of tick
// logic (docs/architecture.md "One tick").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "cubesat_adcs/core/fsw/stages.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/stages.h"

namespace adcs {

/// Everything one tick produced, for logging and statistics.
struct TickRecord {
  double t_s = 0.0;
  TruthState truth;                 ///< at t (before the step)
  EnvironmentSample environment;    ///< at t
  DisturbanceTorques disturbances;  ///< at t
  Vec3 H_N_Nms = Vec3::Zero();      ///< total angular momentum at t, ECI [N m s]
  Vec3 omega_gyro_B = Vec3::Zero();
  Vec3 gyro_bias_true_B = Vec3::Zero();  ///< the gyro's true bias this tick (incl. faults) [rad/s]
  StarTrackerMeasurement star_tracker;
  AttitudeEstimate estimate;
  /// The estimator's health (headless runs only: the graph's monitor leaves it default)
  EstimatorHealth estimator_health;
  TorqueCommand command;
  ActuatorCommand actuators;                   ///< commanded by the flight software
  ActuatorCommand applied;                     ///< what the hardware did over the tick
  double true_error_angle_rad = 0.0;           ///< truth attitude vs target (NaN without target)
  double estimation_error_rad = 0.0;           ///< estimated vs true attitude (NaN before a fix)
  std::vector<FaultDeclaration> fault_events;  ///< faults the flight software declared this tick
};

/// The record of one tick from the truth at t_k and the flight software's outputs of that
/// tick, with its error angles: truth vs target (NaN without a target) and estimate vs truth
/// (NaN before a fix). The headless runner and the graph's monitor both build their records
/// with it.
TickRecord tickRecord(const TruthSample& truth, const StarTrackerMeasurement& star,
                      const AttitudeEstimate& estimate, const TorqueCommand& command,
                      const ActuatorCommand& actuators);

class MissionSimulation {
 public:
  /// The plant runs with plant.mission.seed; the flight software knows only `onboard`.
  MissionSimulation(const PlantConfig& plant, const OnboardConfig& onboard,
                    ActuatorConfig actuators);

  /// One tick at the current time; the truth then advances by the control period.
  TickRecord tick();

  double time_s() const { return truth_.time_s(); }
  double controlPeriod_s() const { return truth_.controlPeriod_s(); }
  double orbitPeriod_s() const { return orbit_period_s_; }
  /// Length of the configured run in ticks (PlantConfig::ticks).
  long ticks() const { return truth_.ticks(); }
  TruthStage& truth() { return truth_; }
  GyroStage& gyro() { return gyro_; }
  StarTrackerStage& starTracker() { return star_tracker_; }
  EstimatorStage& estimator() { return estimator_; }
  FaultStage& faultStage() { return faults_; }
  ModeStage& modeStage() { return mode_; }
  AllocatorStage& allocatorStage() { return allocator_; }

 private:
  double orbit_period_s_;
  TruthStage truth_;
  GyroStage gyro_;
  StarTrackerStage star_tracker_;
  EstimatorStage estimator_;
  FaultStage faults_;
  ModeStage mode_;
  AllocatorStage allocator_;
  /// The flight software's actuator command of the tick before (none before the first).
  std::optional<ActuatorCommand> last_command_;
};

}  // namespace adcs
