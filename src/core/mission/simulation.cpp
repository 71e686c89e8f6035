#include "cubesat_adcs/core/mission/simulation.h"

#include <cmath>
#include <limits>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

MissionSimulation::MissionSimulation(const PlantConfig& plant, const OnboardConfig& onboard,
                                     ActuatorConfig actuators)
    : orbit_period_s_(plant.orbitPeriod_s()),
      truth_(plant),
      gyro_(plant),
      star_tracker_(plant),
      estimator_(onboard),
      faults_(onboard),
      mode_(onboard, actuators),
      allocator_(onboard) {}

TickRecord tickRecord(const TruthSample& truth, const StarTrackerMeasurement& star,
                      const AttitudeEstimate& estimate, const TorqueCommand& command,
                      const ActuatorCommand& actuators) {
  TickRecord r;
  r.t_s = truth.t_s;
  r.truth = truth.state;
  r.environment = truth.environment;
  r.disturbances = truth.disturbances;
  r.H_N_Nms = truth.H_N_Nms;
  r.star_tracker = star;
  r.estimate = estimate;
  r.command = command;
  r.actuators = actuators;
  r.true_error_angle_rad = command.target == PointingTarget::NONE
                               ? std::numeric_limits<double>::quiet_NaN()
                               : errorAngle(r.truth.A_BN, command.A_TN);
  r.estimation_error_rad = estimate.attitude_valid ? errorAngle(estimate.A_BN, r.truth.A_BN)
                                                   : std::numeric_limits<double>::quiet_NaN();
  return r;
}

TickRecord MissionSimulation::tick() {
  const long k = truth_.tick();
  // Plant: the truth at t_k and its sensors (truth_dynamics, gyro, star_tracker).
  const TruthSample& truth = truth_.sample();
  // The bias the tick's samples carry (the random walk steps after each sample).
  const Vec3 gyro_bias_B = gyro_.model().bias_rad_s() + truth.sensor_faults.gyro_bias_rad_s;
  const GyroMeasurement gyro = gyro_.measure(truth);
  const StarTrackerMeasurement star = star_tracker_.measure(truth);
  const WheelMeasurement wheels = WheelTachometerStage().measure(truth);

  // Flight software: estimator (with fault detection), mode manager, allocator.
  const ActuatorCommand* previous = last_command_ ? &*last_command_ : nullptr;
  const AttitudeEstimate estimate =
      estimator_.update(k, gyro, star, previous ? previous->T_p_B : Vec3::Zero());
  const FaultStatus& faults = faults_.update(k, estimate, wheels, previous);
  const TorqueCommand command = mode_.update(k, estimate, wheels, faults).command;
  AllocatorStageOutput a = allocator_.update(k, command, estimate, wheels, faults);
  last_command_ = a.command;

  TickRecord r = tickRecord(truth, star, estimate, command, a.command);
  r.gyro_bias_true_B = gyro_bias_B;
  r.omega_gyro_B = gyro.omega_B_rad_s;
  r.estimator_health = estimator_.health();
  r.fault_events = std::move(a.fault_events);
  // Plant: the truth integrates to t_{k+1} with the command held.
  r.applied = truth_.step(r.actuators);
  return r;
}

}  // namespace adcs
