#include "cubesat_adcs/core/fsw/stages.h"

#include <stdexcept>
#include <string>

namespace adcs {

namespace {
void requireAdvance(long k, long last, const char* stage) {
  if (k <= last) {
    throw std::invalid_argument(std::string(stage) + ": tick " + std::to_string(k) +
                                " does not follow tick " + std::to_string(last));
  }
}
}  // namespace

EstimatorStage::EstimatorStage(const OnboardConfig& onboard)
    : dt_(onboard.control_period_s), estimator_(onboard.estimator, onboard.spacecraft.inertia_B) {}

AttitudeEstimate EstimatorStage::update(long k, const GyroMeasurement& gyro,
                                        const StarTrackerMeasurement& star,
                                        const Vec3& T_p_previous_B) {
  requireAdvance(k, last_tick_, "estimator");
  const double dt = last_tick_ < 0 ? 0.0 : (k - last_tick_) * dt_;
  const AttitudeEstimate e =
      estimator_.update(k * dt_, dt, gyro.omega_B_rad_s, &star, T_p_previous_B);
  last_tick_ = k;
  return e;
}

ModeStage::ModeStage(const OnboardConfig& c, ActuatorConfig actuators)
    : manager_(c.modes, c.control, c.spacecraft.inertia_B, c.jets, c.wheels, actuators,
               c.fault_detection, c.control_period_s,
               OnboardGuidance(c.orbit, c.sun, MissionClock::fromIso8601(c.epoch_utc)),
               Mode::DETUMBLE_COARSE, 0.0) {}

ModeOutput ModeStage::update(long k, const AttitudeEstimate& estimate,
                             const WheelMeasurement& wheels) {
  requireAdvance(k, last_tick_, "mode manager");
  ModeOutput out;
  if (last_tick_ < 0 && k > 0) out.resumed = manager_.resume(estimate, wheels.h_rw_Nms);
  out.command = manager_.update(estimate, wheels.h_rw_Nms);
  last_tick_ = k;
  return out;
}

AllocatorStage::AllocatorStage(const OnboardConfig& c)
    : dt_(c.control_period_s),
      allocator_(c.jets, c.wheels, c.spacecraft.inertia_B, c.allocation),
      fdir_(c.jets, c.fault_detection, c.control_period_s) {}

AllocatorStageOutput AllocatorStage::update(long k, const TorqueCommand& command,
                                            const AttitudeEstimate& estimate,
                                            const WheelMeasurement& wheels) {
  requireAdvance(k, last_tick_, "allocator");
  AllocatorInput in;
  in.config = command.actuators;
  in.desaturating = command.desaturate;
  in.T_c_B = command.T_c_B;
  in.omega_BN_B = estimate.omega_BN_B;
  in.h_rw_Nms = wheels.h_rw_Nms;
  in.dt_s = dt_;
  AllocatorStageOutput out;
  out.fault_events =
      fdir_.beforeAllocation(estimate.d_est_B, estimate.omega_BN_B, wheels.h_rw_Nms, allocator_);
  out.detail = allocator_.allocate(in);
  fdir_.afterAllocation(out.detail);
  out.command.jet_on = out.detail.jet_on;
  out.command.h_dot_rw_Nm = out.detail.h_dot_rw_Nm;
  out.command.T_jets_B = out.detail.T_jets_B;
  out.command.T_p_B = out.detail.T_p_B;
  out.command.propellant_rate_kg_s = out.detail.propellant_rate_kg_s;
  propellant_kg_ += out.detail.propellant_rate_kg_s * dt_;
  last_tick_ = k;
  return out;
}

}  // namespace adcs
