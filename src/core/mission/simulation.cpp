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
      mode_(onboard, actuators),
      allocator_(onboard) {}

TickRecord MissionSimulation::tick() {
  const long k = truth_.tick();
  // Plant: the truth at t_k and its sensors (truth_dynamics, gyro, star_tracker).
  const TruthSample& truth = truth_.sample();
  TickRecord r;
  r.t_s = truth.t_s;
  r.truth = truth.state;
  r.environment = truth.environment;
  r.disturbances = truth.disturbances;
  r.H_N_Nms = truth.H_N_Nms;
  // The bias the tick's samples carry (the random walk steps after each sample).
  r.gyro_bias_true_B = gyro_.model().bias_rad_s() + truth.sensor_faults.gyro_bias_rad_s;
  const GyroMeasurement gyro = gyro_.measure(truth);
  r.omega_gyro_B = gyro.omega_B_rad_s;
  r.star_tracker = star_tracker_.measure(truth);
  WheelMeasurement wheels;
  wheels.h_rw_Nms = truth.state.h_rw_Nms;

  // Flight software: estimator, mode manager, allocator.
  r.estimate = estimator_.update(k, gyro, r.star_tracker, last_T_p_B_);
  r.command = mode_.update(k, r.estimate, wheels).command;
  AllocatorStageOutput a = allocator_.update(k, r.command, r.estimate, wheels);
  r.actuators = a.command;
  r.fault_events = std::move(a.fault_events);
  last_T_p_B_ = r.actuators.T_p_B;

  r.true_error_angle_rad = r.command.target == PointingTarget::NONE
                               ? std::numeric_limits<double>::quiet_NaN()
                               : errorAngle(r.truth.A_BN, r.command.A_TN);
  r.estimation_error_rad = r.estimate.attitude_valid
                               ? errorAngle(r.estimate.A_BN, r.truth.A_BN)
                               : std::numeric_limits<double>::quiet_NaN();

  // Plant: the truth integrates to t_{k+1} with the command held.
  r.applied = truth_.step(r.actuators);
  return r;
}

}  // namespace adcs
