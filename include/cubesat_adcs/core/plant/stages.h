// The plant's work per control tick, as the headless runner (adcs_sim) and the simulator
// nodes (truth_dynamics, gyro, star_tracker) both run it: one stage per node (the wheel
// tachometers' in the truth's node), each taking and returning core structs. Tick k:
// TruthStage::sample() gives the truth at t_k; the sensor stages measure it; the flight software
// answers with the tick's actuator command; TruthStage::step() holds it over the tick and advances
// to t_{k+1}.
#pragma once

#include <cstdint>
#include <memory>

#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/status_report.h"
#include "cubesat_adcs/core/plant/faults.h"
#include "cubesat_adcs/core/plant/gyro.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/star_tracker.h"
#include "cubesat_adcs/core/plant/truth_dynamics.h"

namespace adcs {

/// Injected sensor faults active during a tick. The truth owns the whole fault schedule and
/// passes these on with its state (sim/state), so every sensor applies them on exactly the
/// tick the schedule says, whatever the order messages arrive in.
struct SensorFaults {
  bool star_tracker_blackout = false;   ///< no valid star-tracker output
  Vec3 gyro_bias_rad_s = Vec3::Zero();  ///< added to the gyro output, BODY [rad/s]
};

/// The truth at the start of one tick (before the step), as sim/state carries it.
struct TruthSample {
  long tick = 0;
  double t_s = 0.0;                 ///< k * control period [s]
  TruthState state;                 ///< attitude, rate, wheel momenta, propellant
  EnvironmentSample environment;    ///< orbit, Sun, shadow, density, field at t
  DisturbanceTorques disturbances;  ///< the four disturbance torques at t, BODY [N m]
  Vec3 H_N_Nms = Vec3::Zero();      ///< total angular momentum, body + wheels, ECI [N m s]
  SensorFaults sensor_faults;
};

/// The truth_dynamics node's stage: the truth dynamics, the environment and the actuator
/// faults of the schedule (config mission/faults plus what is injected at run time).
class TruthStage {
 public:
  /// The run seed is plant.mission.seed. Throws ConfigError / std::invalid_argument.
  explicit TruthStage(const PlantConfig& plant);

  /// The truth at the current tick (computed once per tick, then cached).
  const TruthSample& sample();

  /// Hold `commanded` over the current tick (jets, wheel rates): injected actuator faults
  /// applied, wheel limits applied (limitWheelRates), truth integrated to the next tick.
  /// Returns what the hardware actually did over the tick (sim/applied_command): the jets
  /// that were open, the applied wheel rates, their torque T_jets - A h_dot - w x A h with
  /// the true w and h at the start of the tick, and the propellant flow.
  ActuatorCommand step(const ActuatorCommand& commanded);

  /// Add a fault to the schedule. Its start is moved up to the tick grid and to no earlier
  /// than the next tick (the current one may already have been measured). Throws
  /// std::invalid_argument naming the field; returns the fault as scheduled.
  Fault schedule(Fault fault);

  long tick() const { return tick_; }
  double time_s() const { return tick_ * dt_; }
  double controlPeriod_s() const { return dt_; }
  long ticks() const { return ticks_; }
  const FaultSchedule& faults() const { return faults_; }
  const PlantConfig& config() const { return plant_; }
  TruthDynamics& dynamics() { return *truth_; }

 private:
  PlantConfig plant_;
  double dt_;
  long ticks_;
  std::unique_ptr<Environment> environment_;
  std::unique_ptr<TruthDynamics> truth_;
  TruthState state_;
  FaultSchedule faults_;
  long tick_ = 0;
  TruthSample sample_;
  bool sampled_ = false;
};

/// The gyro node's stage: the gyro as the sim side runs it once per control tick, the
/// average of the samples of the rate held over the tick (a decimating IMU output), plus an
/// injected bias step.
class GyroStage {
 public:
  /// Throws std::invalid_argument when the gyro rate is not a whole multiple of the tick
  /// rate. Draws from the run seed plant.mission.seed.
  explicit GyroStage(const PlantConfig& plant);
  GyroMeasurement measure(const TruthSample& truth);
  /// Noise 1-sigma of one averaged output per axis, ARW / sqrt(control period) [rad/s].
  double outputSigma_rad_s() const { return output_sigma_rad_s_; }
  int samplesPerTick() const { return samples_per_tick_; }
  GyroModel& model() { return gyro_; }

 private:
  GyroModel gyro_;
  int samples_per_tick_;
  double output_sigma_rad_s_;
};

/// The star-tracker node's stage: one sample every 1 / (rate_hz * control_period_s) ticks
/// (every tick at the default 10 Hz), an invalid measurement on the ticks between.
class StarTrackerStage {
 public:
  explicit StarTrackerStage(const PlantConfig& plant);
  StarTrackerMeasurement measure(const TruthSample& truth);
  const StarTrackerModel& model() const { return tracker_; }
  /// The "availability" diagnostic: samples with and without a fix so far.
  StatusReport report() const;

 private:
  StarTrackerModel tracker_;
  long ticks_per_sample_;
  long valid_ = 0, blinded_ = 0;  ///< sample ticks with and without a fix
};

/// The wheel tachometers' stage: the momentum of each wheel as its tachometer reads it once
/// per control tick (sensors/wheels, the flight software's WheelMeasurement). The tachometers
/// are ideal: no noise, no quantisation, no fault of their own, so the reading is the truth's
/// h_rw at the start of the tick.
class WheelTachometerStage {
 public:
  WheelMeasurement measure(const TruthSample& truth) const;
};

}  // namespace adcs
