// The flight software's work per control tick, as the headless runner (adcs_sim) and the
// flight-software nodes (estimator, mode_manager, allocator) both run it: one stage per
// node, each taking and returning core structs, built from the on-board configuration only.
// Tick k: EstimatorStage (gyro + star tracker of tick k, torque delivered over tick k-1) ->
// FaultStage (the estimate's residual, wheels, the command of tick k-1; in the estimator
// node) -> ModeStage (estimate, wheels, fault verdicts) -> AllocatorStage (torque command,
// estimate, wheels, fault verdicts) -> the actuator command of tick k.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/status_report.h"
#include "cubesat_adcs/core/fsw/allocator.h"
#include "cubesat_adcs/core/fsw/estimator.h"
#include "cubesat_adcs/core/fsw/fault_detection.h"
#include "cubesat_adcs/core/fsw/mode_manager.h"
#include "cubesat_adcs/core/fsw/onboard_config.h"

namespace adcs {

/// The estimator node's stage.
class EstimatorStage {
 public:
  explicit EstimatorStage(const OnboardConfig& onboard);

  /// Tick k with its gyro output and star-tracker sample and the torque T_p the actuators
  /// delivered over the previous tick. The first tick initialises (dt = 0); later ticks
  /// propagate over (k - previous k) control periods. Throws std::invalid_argument (state
  /// unchanged) on a tick that does not advance or non-finite inputs.
  AttitudeEstimate update(long k, const GyroMeasurement& gyro, const StarTrackerMeasurement& star,
                          const Vec3& T_p_previous_B);

  long lastTick() const { return last_tick_; }
  const AttitudeEstimator& estimator() const { return estimator_; }
  const MomentumResidual& residual() const { return residual_; }
  /// The estimator's health after the latest update (fsw/estimator_health); default before
  /// the first.
  const EstimatorHealth& health() const { return health_; }
  /// The "attitude" diagnostic: the source of the latest estimate, rejected fixes and, for
  /// the MEKF, the NIS against its gate and the counters of health().
  StatusReport report() const;

 private:
  double dt_;
  AttitudeEstimator estimator_;
  MomentumResidual residual_;  ///< from the gyro (bias removed) and T_p, for fault detection
  EstimatorHealth health_;
  long last_tick_ = -1;
};

/// Fault detection and isolation, the one owner of the flight software's fault verdicts
/// (FaultMonitor), run by the estimator node after EstimatorStage: the residual is the
/// estimator's, and the command of the tick before is what it covers.
class FaultStage {
 public:
  explicit FaultStage(const OnboardConfig& onboard);

  /// Tick k with its estimate and wheel tachometers, and the flight software's actuator
  /// command of tick k-1 (nullptr: none, on the first tick or when it did not arrive).
  /// Throws std::invalid_argument when k does not advance or an input is not finite.
  const FaultStatus& update(long k, const AttitudeEstimate& estimate,
                            const WheelMeasurement& wheels, const ActuatorCommand* previous);

  const FaultMonitor& monitor() const { return monitor_; }
  long lastTick() const { return last_tick_; }
  /// The "fault detection" diagnostic: OK, WARN while a jet fault is not yet isolated or
  /// once a verdict was given; the residual, its bound and the threshold.
  StatusReport report() const;

 private:
  FaultMonitor monitor_;
  long last_tick_ = -1;
};

/// What the mode manager produced in one tick.
struct ModeOutput {
  TorqueCommand command;
  /// Set on the first tick of a mode manager that joined a running mission (k > 0, e.g.
  /// respawned): the mode it resumed, with the reason. command.transition may follow it.
  std::optional<Transition> resumed;
};

/// The mode manager node's stage: on-board guidance, the mode machine and the control law.
class ModeStage {
 public:
  /// `actuators` is the mission's actuator set (jets or wheels_and_jets).
  ModeStage(const OnboardConfig& onboard, ActuatorConfig actuators);

  /// Tick k with this tick's estimate, wheel tachometers and fault verdicts. Throws
  /// std::invalid_argument when k does not advance.
  ModeOutput update(long k, const AttitudeEstimate& estimate, const WheelMeasurement& wheels,
                    const FaultStatus& faults);

  /// Commanded mode change (fsw/set_mode), judged with the latest inputs.
  CommandResult command(Mode target);
  /// The latest mode change (fsw/get_status); before any, the initial mode ("initial mode",
  /// from = to, at t = 0).
  const ModeChange& lastChange() const { return last_change_; }

  const ModeManager& manager() const { return manager_; }
  long lastTick() const { return last_tick_; }
  long ticks() const { return ticks_; }
  /// Sim time of the latest tick's estimate [s] and its pointing error [rad].
  double lastTime_s() const { return last_t_s_; }
  double lastErrorAngle_rad() const { return last_error_rad_; }
  /// The "mode" diagnostic: the mode (WARN in SAFE), time in it, error, fault flag.
  StatusReport report() const;

 private:
  ModeManager manager_;
  long last_tick_ = -1, ticks_ = 0;
  double last_t_s_ = 0.0, last_error_rad_ = 0.0;
  ModeChange last_change_;
};

/// What the allocator produced in one tick.
struct AllocatorStageOutput {
  ActuatorCommand command;                     ///< actuators/command of the tick
  AllocatorOutput detail;                      ///< with the torque the jets were asked for
  std::vector<FaultDeclaration> fault_events;  ///< verdicts applied this tick, with what was done
};

/// The allocator node's stage: the accommodation of the fault verdicts (FaultStage), then the
/// allocation of the commanded torque to jets and wheels.
class AllocatorStage {
 public:
  explicit AllocatorStage(const OnboardConfig& onboard);

  /// Tick k. Throws std::invalid_argument when k does not advance or an input is not finite.
  AllocatorStageOutput update(long k, const TorqueCommand& command,
                              const AttitudeEstimate& estimate, const WheelMeasurement& wheels,
                              const FaultStatus& faults);

  const Allocator& allocator() const { return allocator_; }
  double commandedPropellant_kg() const { return propellant_kg_; }
  long lastTick() const { return last_tick_; }
  /// Every fault event so far, "t=<s> s: <event>".
  const std::vector<std::string>& eventLog() const { return event_log_; }
  /// The "actuator health" diagnostic: OK, WARN while accommodating faults, ERROR without
  /// usable wheels; the events listed.
  StatusReport healthReport() const;
  /// The "propellant" diagnostic.
  StatusReport propellantReport() const;

 private:
  /// Applies the verdicts new this tick; returns them with what was done.
  std::vector<FaultDeclaration> accommodate(const FaultStatus& faults);

  double dt_;
  Allocator allocator_;
  double propellant_kg_ = 0.0;
  long last_tick_ = -1;
  std::vector<std::string> event_log_;
};

}  // namespace adcs
