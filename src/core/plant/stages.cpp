#include "cubesat_adcs/core/plant/stages.h"

#include <cmath>
#include <stdexcept>

namespace adcs {

TruthStage::TruthStage(const PlantConfig& plant)
    : plant_(plant),
      dt_(plant.control_period_s),
      ticks_(plant.ticks()),
      environment_(makeEnvironment(plant_)),
      truth_(std::make_unique<TruthDynamics>(plant_.spacecraft, plant_.jets, plant_.wheels,
                                             *environment_, plant_.environment.torques,
                                             plant_.mission.seed, plant_.mission.physics_substeps)),
      state_(truth_->initialState(0.0, plant_.mission.initial_A_BN,
                                  plant_.mission.initial_omega_BN_B,
                                  plant_.mission.initial_h_rw_Nms)) {
  for (const Fault& f : plant_.mission.faults.faults()) faults_.add(f);
}

const TruthSample& TruthStage::sample() {
  if (sampled_) return sample_;
  // Sim time as an integer count of ticks, so it carries no accumulated round-off.
  const double t = time_s();
  state_.t_s = t;
  sample_.tick = tick_;
  sample_.t_s = t;
  sample_.state = state_;
  sample_.environment = truth_->environmentAt(t);
  sample_.disturbances = truth_->disturbances(state_);
  sample_.H_N_Nms = truth_->angularMomentum_N(state_);
  sample_.sensor_faults.star_tracker_blackout = faults_.starTrackerBlackout(t);
  sample_.sensor_faults.gyro_bias_rad_s = faults_.gyroBias_rad_s(t);
  sampled_ = true;
  return sample_;
}

ActuatorCommand TruthStage::step(const ActuatorCommand& commanded) {
  sample();
  const double t = time_s();
  const Vec3 omega_B = state_.omega_BN_B;
  const Vec4 h = state_.h_rw_Nms;
  ActuatorCommand u = faults_.applyToActuators(commanded, t);
  if (plant_.jets.latch_valve && !u.latch_valve_open) u.jet_on.fill(false);  // none can fire
  const ActuatorEffect effect = truth_->step(state_, dt_, u);
  ActuatorCommand applied;
  applied.jet_on = u.jet_on;
  applied.latch_valve_open = !plant_.jets.latch_valve || u.latch_valve_open;
  applied.h_dot_rw_Nm = effect.h_dot_rw_Nm;
  applied.T_jets_B = effect.T_jets_B;
  const Vec3 Ah = plant_.wheels.A_rw * h;
  applied.T_p_B =
      deliveredTorque_B(effect.T_jets_B, plant_.wheels, effect.h_dot_rw_Nm, omega_B, Ah);
  applied.propellant_rate_kg_s = effect.jets_open * plant_.jets.massFlowPerJet_kg_s();
  ++tick_;
  sampled_ = false;
  return applied;
}

Fault TruthStage::schedule(Fault f) {
  validate(f);
  const double k_start =
      std::max(std::ceil(f.start_s / dt_ - 1e-9), static_cast<double>(tick_ + 1));
  f.start_s = k_start * dt_;
  faults_.add(f);
  return f;
}

GyroStage::GyroStage(const PlantConfig& plant)
    : gyro_(plant.gyro, plant.mission.seed), samples_per_tick_(0) {
  const double dt = plant.control_period_s;
  const double n = plant.gyro.sample_rate_hz * dt;
  samples_per_tick_ = static_cast<int>(std::lround(n));
  if (samples_per_tick_ < 1 || std::abs(n - samples_per_tick_) > 1e-9) {
    throw std::invalid_argument(
        "sensors/gyro/sample_rate_hz: must be a whole multiple of the control rate 1 / "
        "mission/control_period_s");
  }
  // The average of n samples of sigma ARW / sqrt(t_s) each: ARW / sqrt(n t_s).
  output_sigma_rad_s_ = plant.gyro.arw_rad_sqrt_s / std::sqrt(dt);
}

GyroMeasurement GyroStage::measure(const TruthSample& truth) {
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < samples_per_tick_; ++i) sum += gyro_.sample(truth.state.omega_BN_B);
  GyroMeasurement m;
  m.omega_B_rad_s = sum / samples_per_tick_ + truth.sensor_faults.gyro_bias_rad_s;
  return m;
}

StarTrackerStage::StarTrackerStage(const PlantConfig& plant)
    : tracker_(plant.star_tracker, plant.mission.seed),
      ticks_per_sample_(starTrackerTicksPerSample(plant.star_tracker, plant.control_period_s)) {
  if (ticks_per_sample_ < 1) {
    throw std::invalid_argument(
        "sensors/star_tracker/rate_hz: must not exceed the control rate 1 / "
        "mission/control_period_s");
  }
}

StarTrackerMeasurement StarTrackerStage::measure(const TruthSample& truth) {
  // Between samples (control faster than the tracker) there is no output: no draw either,
  // so the sample sequence does not depend on the control rate.
  if (truth.tick % ticks_per_sample_ != 0) return StarTrackerMeasurement{};
  tracker_.setBlackout(truth.sensor_faults.star_tracker_blackout);
  const StarTrackerMeasurement m =
      tracker_.measure(truth.state.A_BN, truth.environment.sun_dir_N, truth.environment.orbit.r_N);
  ++(m.valid ? valid_ : blinded_);
  return m;
}

StatusReport StarTrackerStage::report() const {
  const bool blackout = tracker_.blackout();
  StatusReport r(blackout ? StatusReport::Level::kWarn : StatusReport::Level::kOk,
                 blackout        ? "blackout (injected fault)"
                 : blinded_ == 0 ? "tracking"
                                 : "blinded at times");
  r.add("valid samples", valid_).add("blinded samples", blinded_);
  return r;
}

WheelMeasurement WheelTachometerStage::measure(const TruthSample& truth) const {
  return WheelMeasurement{truth.state.h_rw_Nms};
}

}  // namespace adcs
