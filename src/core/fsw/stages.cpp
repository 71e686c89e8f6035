#include "cubesat_adcs/core/fsw/stages.h"

#include <array>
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
/// The fault verdicts as both reports print them: the units of each kind, " jet_1 jet_3".
struct VerdictLists {
  std::string open, closed, wheels;

  bool empty() const { return open.empty() && closed.empty() && wheels.empty(); }
  /// " stuck open: jet_1 stuck closed: jet_2 failed: rw_3", the kinds present.
  std::string text() const {
    std::string what;
    if (!open.empty()) what += " stuck open:" + open;
    if (!closed.empty()) what += " stuck closed:" + closed;
    if (!wheels.empty()) what += " failed:" + wheels;
    return what;
  }
};

VerdictLists verdictLists(const std::array<bool, 4>& jet_stuck_open,
                          const std::array<bool, 4>& jet_stuck_closed,
                          const std::array<bool, 4>& wheel_failed) {
  VerdictLists v;
  for (std::size_t i = 0; i < 4; ++i) {
    if (jet_stuck_open[i]) v.open += " jet_" + std::to_string(i + 1);
    if (jet_stuck_closed[i]) v.closed += " jet_" + std::to_string(i + 1);
    if (wheel_failed[i]) v.wheels += " rw_" + std::to_string(i + 1);
  }
  return v;
}

}  // namespace

EstimatorStage::EstimatorStage(const OnboardConfig& onboard)
    : dt_(onboard.control_period_s),
      estimator_(onboard.estimator, onboard.spacecraft.inertia_B),
      residual_(onboard.spacecraft.inertia_B, onboard.fault_detection) {}

AttitudeEstimate EstimatorStage::update(long k, const GyroMeasurement& gyro,
                                        const StarTrackerMeasurement& star,
                                        const Vec3& T_p_previous_B) {
  requireAdvance(k, last_tick_, "estimator");
  const double dt = last_tick_ < 0 ? 0.0 : (k - last_tick_) * dt_;
  const Mekf& mekf = estimator_.mekf();
  // Each sample the MEKF's gate tests counts once, accepted or rejected.
  const std::uint64_t tested = mekf.acceptedUpdates() + mekf.rejectedUpdates();
  AttitudeEstimate e = estimator_.update(k * dt_, dt, gyro.omega_B_rad_s, &star, T_p_previous_B);
  health_ = estimator_.health(mekf.acceptedUpdates() + mekf.rejectedUpdates() != tested);
  residual_.update(gyro.omega_B_rad_s - e.gyro_bias_B, T_p_previous_B, dt);
  e.torque_residual_B = residual_.residual_B();
  e.torque_residual_bound_Nm = residual_.bound_Nm();
  last_tick_ = k;
  return e;
}

StatusReport EstimatorStage::report() const {
  const AttitudeEstimate& e = estimator_.estimate();
  StatusReport r(e.attitude_valid ? StatusReport::Level::kOk : StatusReport::Level::kWarn,
                 e.attitude_source == AttitudeSource::STAR_TRACKER       ? "star tracker"
                 : e.attitude_source == AttitudeSource::GYRO_PROPAGATION ? "gyro propagation"
                                                                         : "no attitude");
  r.add("time since fix [s]", e.time_since_fix_s)
      .add("rejected star fixes", estimator_.rejectedFixCount());
  if (health_.type == EstimatorType::kMekf) {
    r.add("NIS (last star sample) [-]", health_.nis)
        .add("NIS gate [-]", health_.nis_threshold)
        .add("NIS window mean [-]", health_.window_mean_nis)
        .add("NIS window bound [-]", health_.window_mean_bound)
        .add("accepted star samples", health_.accepted_samples)
        .add("rejected star samples", health_.rejected_samples)
        .add("bias changes", health_.bias_change_events);
  }
  return r;
}

FaultStage::FaultStage(const OnboardConfig& c)
    : monitor_(c.jets, c.fault_detection, c.control_period_s) {}

const FaultStatus& FaultStage::update(long k, const AttitudeEstimate& estimate,
                                      const WheelMeasurement& wheels,
                                      const ActuatorCommand* previous) {
  requireAdvance(k, last_tick_, "fault detection");
  const FaultStatus& s =
      monitor_.update(estimate.t_s, estimate.torque_residual_B, estimate.torque_residual_bound_Nm,
                      wheels.h_rw_Nms, previous);
  last_tick_ = k;
  return s;
}

StatusReport FaultStage::report() const {
  const FaultStatus& s = monitor_.status();
  std::string verdicts = verdictLists(s.jet_stuck_open, s.jet_stuck_closed, s.wheel_failed).text();
  if (s.jet_fault_not_isolated) verdicts += " jet fault not isolated";
  const bool pending = s.jet_fault_pending;
  StatusReport r(
      pending || !verdicts.empty() ? StatusReport::Level::kWarn : StatusReport::Level::kOk,
      pending ? "jet fault detected, not yet isolated"
              : (verdicts.empty() ? "no fault" : "faults:" + verdicts));
  r.add("jet fault detected", s.jet_fault_detected)
      .add("|residual| [N m]", s.residual_Nm)
      .add("residual bound [N m]", s.bound_Nm)
      .add("stuck-jet threshold [N m]", s.threshold_Nm);
  return r;
}

ModeStage::ModeStage(const OnboardConfig& c, ActuatorConfig actuators)
    : manager_(c.modes, c.control, c.spacecraft.inertia_B, c.jets, c.wheels, actuators,
               c.allocation, c.control_period_s,
               OnboardGuidance(c.orbit, c.sun, MissionClock::fromIso8601(c.epoch_utc)),
               Mode::DETUMBLE_COARSE, 0.0),
      last_change_{{manager_.mode(), manager_.mode(), 0.0, "initial mode"}, false} {}

ModeOutput ModeStage::update(long k, const AttitudeEstimate& estimate,
                             const WheelMeasurement& wheels, const FaultStatus& faults) {
  requireAdvance(k, last_tick_, "mode manager");
  ModeOutput out;
  if (last_tick_ < 0 && k > 0) out.resumed = manager_.resume(estimate, wheels.h_rw_Nms, faults);
  out.command = manager_.update(estimate, wheels.h_rw_Nms, faults);
  last_tick_ = k;
  ++ticks_;
  last_t_s_ = estimate.t_s;
  last_error_rad_ = out.command.error_angle_rad;
  if (out.resumed) last_change_ = {*out.resumed, false};
  if (out.command.transition) last_change_ = {*out.command.transition, false};
  return out;
}

CommandResult ModeStage::command(Mode target) {
  CommandResult r = manager_.command(target);
  if (r.transition) last_change_ = {*r.transition, true};
  return r;
}

StatusReport ModeStage::report() const {
  const Mode m = manager_.mode();
  StatusReport r(m == Mode::SAFE ? StatusReport::Level::kWarn : StatusReport::Level::kOk,
                 modeName(m));
  r.add("time in mode [s]", manager_.machine().timeInMode(last_t_s_))
      .add("error angle [deg]", last_error_rad_ * kRadToDeg)
      .add("actuator fault detected", manager_.faults().jet_fault_detected);
  return r;
}

AllocatorStage::AllocatorStage(const OnboardConfig& c)
    : dt_(c.control_period_s), allocator_(c.jets, c.wheels, c.spacecraft.inertia_B, c.allocation) {}

std::vector<FaultDeclaration> AllocatorStage::accommodate(const FaultStatus& faults) {
  using Kind = FaultDeclaration::Kind;
  // Every latched verdict not yet applied (a restarted allocator applies the earlier ones
  // too), in the monitor's order: jets, the unisolated jet fault, wheels.
  std::vector<FaultDeclaration> applied;
  const auto verdict = [&](Kind kind, int unit, const std::string& what) {
    for (const FaultDeclaration& d : faults.declared) {
      if (d.kind == kind && d.unit == unit) return d;
    }
    return FaultDeclaration{kind, unit, faults.t_s, 0.0, what + " (declared earlier)"};
  };
  for (int j = 1; j <= 4; ++j) {
    const auto i = static_cast<std::size_t>(j - 1);
    const std::string jet = "jet_" + std::to_string(j);
    if (faults.jet_stuck_open[i] && !allocator_.jetsStuckOn()[i]) {
      FaultDeclaration d = verdict(Kind::kJetStuckOpen, j, jet + " isolated as stuck open");
      allocator_.setJetStuckOn(j);
      d.text += allocator_.latchValveClosed()
                    ? ": latch valve closed, no jet fires, the wheels control"
                    : ": always opened, balanced by the others";
      applied.push_back(std::move(d));
    }
    if (faults.jet_stuck_closed[i] && !allocator_.jetsStuckOff()[i]) {
      FaultDeclaration d = verdict(Kind::kJetStuckClosed, j, jet + " isolated as stuck closed");
      allocator_.setJetStuckOff(j);
      d.text += ": no longer selected, the other jets go on";
      applied.push_back(std::move(d));
    }
  }
  if (faults.jet_fault_not_isolated && !allocator_.latchValveClosed() &&
      allocator_.jets().latch_valve) {
    FaultDeclaration d = verdict(Kind::kJetNotIsolated, 0, "jet fault not isolated");
    allocator_.closeLatchValve();
    d.text += ": latch valve closed, no jet fires, the wheels control";
    applied.push_back(std::move(d));
  }
  for (int w = 1; w <= 4; ++w) {
    if (faults.wheel_failed[static_cast<std::size_t>(w - 1)] &&
        !allocator_.wheelsFailed()[static_cast<std::size_t>(w - 1)]) {
      FaultDeclaration d =
          verdict(Kind::kWheelFailed, w, "rw_" + std::to_string(w) + " declared failed");
      allocator_.setWheelFailed(w);
      d.text += allocator_.wheelsUsable() ? ": allocating over the remaining wheels"
                                          : ": too few wheels left, jets take over";
      applied.push_back(std::move(d));
    }
  }
  return applied;
}

AllocatorStageOutput AllocatorStage::update(long k, const TorqueCommand& command,
                                            const AttitudeEstimate& estimate,
                                            const WheelMeasurement& wheels,
                                            const FaultStatus& faults) {
  requireAdvance(k, last_tick_, "allocator");
  AllocatorInput in;
  in.config = command.actuators;
  in.desaturating = command.desaturate;
  in.damping = dampsRate(command.mode);
  in.T_c_B = command.T_c_B;
  in.omega_BN_B = estimate.omega_BN_B;
  in.h_rw_Nms = wheels.h_rw_Nms;
  in.dt_s = dt_;
  AllocatorStageOutput out;
  out.fault_events = accommodate(faults);
  out.detail = allocator_.allocate(in);
  out.command.jet_on = out.detail.jet_on;
  out.command.h_dot_rw_Nm = out.detail.h_dot_rw_Nm;
  out.command.T_jets_B = out.detail.T_jets_B;
  out.command.T_p_B = out.detail.T_p_B;
  out.command.propellant_rate_kg_s = out.detail.propellant_rate_kg_s;
  out.command.latch_valve_open = out.detail.latch_valve_open;
  propellant_kg_ += out.detail.propellant_rate_kg_s * dt_;
  last_tick_ = k;
  for (const FaultDeclaration& event : out.fault_events) {
    event_log_.push_back("t=" + std::to_string(k * dt_) + " s: " + event.text);
  }
  return out;
}

StatusReport AllocatorStage::healthReport() const {
  const VerdictLists v =
      verdictLists(allocator_.jetsStuckOn(), allocator_.jetsStuckOff(), allocator_.wheelsFailed());
  StatusReport r;
  if (v.empty() && !allocator_.latchValveClosed()) {
    r = StatusReport(StatusReport::Level::kOk, "all actuators healthy");
  } else {
    std::string what = v.text();
    if (allocator_.latchValveClosed()) what += " (latch valve closed)";
    r = StatusReport(
        allocator_.wheelsUsable() ? StatusReport::Level::kWarn : StatusReport::Level::kError,
        "accommodating actuator faults:" + what);
  }
  const auto list = [](const std::string& s) {
    return s.empty() ? std::string("none") : s.substr(1);
  };
  r.add("jets stuck open", list(v.open))
      .add("jets stuck closed", list(v.closed))
      .add("latch valve", allocator_.latchValveClosed() ? "closed" : "open")
      .add("wheels failed", list(v.wheels))
      .add("wheels usable", allocator_.wheelsUsable());
  for (std::size_t i = 0; i < event_log_.size(); ++i) {
    r.add("event " + std::to_string(i + 1), event_log_[i]);
  }
  return r;
}

StatusReport AllocatorStage::propellantReport() const {
  StatusReport r(StatusReport::Level::kOk, "commanded propellant");
  r.add("commanded propellant [g]", propellant_kg_ * 1e3);
  return r;
}

}  // namespace adcs
