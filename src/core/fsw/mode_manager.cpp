#include "cubesat_adcs/core/fsw/mode_manager.h"

#include <cmath>
#include <limits>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {
const Mat3& targetOf(const GuidanceSample& g, PointingTarget t) {
  return t == PointingTarget::SUN ? g.A_SN : g.A_LN;
}
const Vec3& targetRateOf(const GuidanceSample& g, PointingTarget t) {
  return t == PointingTarget::SUN ? g.omega_SN_S : g.omega_LN_L;
}
}  // namespace

namespace {
/// The mode machine ends each detumbling phase at its law's cut-off (ModeParams).
ModeParams withDetumbleCutoffs(ModeParams modes, const DetumbleParams& detumble) {
  modes.detumble_coarse_done_rad_s = detumble.coarse_cutoff_rad_s;
  modes.detumble_fine_done_rad_s = detumble.fine_cutoff_rad_s;
  return modes;
}
}  // namespace

ModeManager::ModeManager(const ModeParams& modes, const ControlParams& control,
                         const Mat3& inertia_B, const JetSet& jets, const WheelSet& wheels,
                         ActuatorConfig actuators, const AllocationParams& allocation, double dt_s,
                         OnboardGuidance guidance, Mode initial, double t0_s)
    : machine_(withDetumbleCutoffs(modes, control.detumble), initial, t0_s),
      control_(control),
      gains_(makePointingGains(control.pointing, actuators, inertia_B)),
      wheel_gains_(makePointingGains(control.pointing, ActuatorConfig::kWheelsAndJets, inertia_B)),
      wheels_(wheels),
      actuators_(actuators),
      guidance_(std::move(guidance)),
      desaturation_(jets, wheels, allocation, dt_s),
      jets_latch_valve_(jets.latch_valve) {
  last_inputs_.t_s = t0_s;
  last_inputs_.actuators = actuators;
}

ModeInputs ModeManager::inputs(const AttitudeEstimate& e, const GuidanceSample& g,
                               const Vec4& h) const {
  ModeInputs in;
  in.t_s = e.t_s;
  // The measured rate (gyro), not the observer's estimate: while the jets kick the body by a
  // rate quantum each tick, the extended state observer lags the gyro by up to 0.1 deg/s
  // (docs/results.md "Detumbling that stalls"), and the phase exits must see
  // the rate the body has.
  in.omega_norm_rad_s = e.omega_gyro_B.norm();
  in.attitude_valid = e.attitude_valid;
  const PointingTarget target = pointingTarget(machine_.mode(), g.sunlit);
  in.error_angle_rad = (e.attitude_valid && target != PointingTarget::NONE)
                           ? rotationAngle(e.A_BN * targetOf(g, target).transpose())
                           : std::numeric_limits<double>::quiet_NaN();
  in.sunlit = g.sunlit;
  in.pericenter_crossed = g.pericenter_crossed;
  in.wheel_momentum_fraction = h.cwiseAbs().maxCoeff() / wheels_.max_momentum_Nms;
  in.stored_momentum_Nms = (wheels_.A_rw * h).norm();
  in.momentum_removed = desaturation_.removed(h);
  in.actuators = actuators_;
  in.actuator_fault = faults_.jet_fault_detected;
  return in;
}

void ModeManager::takeVerdicts(const FaultStatus& faults) {
  for (int j = 1; j <= 4; ++j) {
    if (faults.jet_stuck_closed[static_cast<std::size_t>(j - 1)]) desaturation_.setJetStuckOff(j);
  }
  faults_ = faults;
}

TorqueCommand ModeManager::update(const AttitudeEstimate& e, const Vec4& h_rw_Nms,
                                  const FaultStatus& faults) {
  const GuidanceSample g = guidance_.at(e.t_s);
  desaturation_.observe(h_rw_Nms);
  takeVerdicts(faults);
  last_inputs_ = inputs(e, g, h_rw_Nms);
  TorqueCommand c;
  c.t_s = e.t_s;
  c.transition = machine_.update(last_inputs_);
  c.mode = machine_.mode();
  c.sunlit = g.sunlit;
  c.pericenter_crossed = g.pericenter_crossed;
  c.target = pointingTarget(c.mode, g.sunlit);
  c.error_angle_rad = std::numeric_limits<double>::quiet_NaN();
  c.actuators = ActuatorConfig::kJets;
  switch (c.mode) {
    case Mode::DETUMBLE_COARSE:
      c.T_c_B = detumbleCoarseTorque(control_.detumble, e.omega_gyro_B);
      break;
    case Mode::DETUMBLE_FINE:
      c.T_c_B = detumbleFineTorque(control_.detumble, e.omega_BN_B, e.d_est_B);
      break;
    case Mode::SAFE:
      safe(c, e, g);
      break;
    case Mode::SLEW:
    case Mode::SUN_POINTING:
    case Mode::EARTH_POINTING:
    case Mode::DESATURATION: {
      c.actuators = actuators_;
      c.desaturate = c.mode == Mode::DESATURATION && actuators_ == ActuatorConfig::kWheelsAndJets;
      c.A_TN = targetOf(g, c.target);
      if (e.attitude_valid) {
        const PointingResult p =
            pointingTorque(gains_, e.A_BN, c.A_TN, e.omega_BN_B, targetRateOf(g, c.target));
        c.T_c_B = p.T_c_B;
        c.error_angle_rad = p.error_angle_rad;
      }
      break;
    }
  }
  return c;
}

void ModeManager::safe(TorqueCommand& c, const AttitudeEstimate& e, const GuidanceSample& g) {
  // Power-safe: the panel normal to the Sun. A jet fault closes the latch valve (allocator):
  // the wheels then point and nothing can be dumped; otherwise the mission's actuators point
  // and, with wheels, the jets dump their momentum whenever it is high, until removed, so no
  // wheel saturates. Without an attitude: the rate hold (phase-2 law).
  const bool jets_isolated = faults_.jet_fault_detected && jets_latch_valve_;
  c.actuators = jets_isolated ? ActuatorConfig::kWheelsAndJets : actuators_;
  const bool wheels = c.actuators == ActuatorConfig::kWheelsAndJets;
  if (!wheels || jets_isolated) {
    safe_desaturating_ = false;
  } else if (last_inputs_.wheel_momentum_fraction >
             machine_.params().desaturation_momentum_fraction) {
    safe_desaturating_ = true;
  } else if (last_inputs_.momentum_removed) {
    safe_desaturating_ = false;
  }
  c.desaturate = safe_desaturating_;
  c.A_TN = targetOf(g, c.target);
  if (!e.attitude_valid) {
    c.T_c_B = safeRateHoldTorque(control_.detumble, e.omega_BN_B, e.d_est_B);
    return;
  }
  const PointingResult p = pointingTorque(wheels ? wheel_gains_ : gains_, e.A_BN, c.A_TN,
                                          e.omega_BN_B, targetRateOf(g, c.target));
  c.T_c_B = p.T_c_B;
  c.error_angle_rad = p.error_angle_rad;
}

Transition ModeManager::resume(const AttitudeEstimate& e, const Vec4& h_rw_Nms,
                               const FaultStatus& faults) {
  const GuidanceSample g = guidance_.at(e.t_s);
  takeVerdicts(faults);
  ModeInputs in = inputs(e, g, h_rw_Nms);
  const PointingTarget target = g.sunlit ? PointingTarget::SUN : PointingTarget::LVLH;
  in.error_angle_rad = e.attitude_valid ? rotationAngle(e.A_BN * targetOf(g, target).transpose())
                                        : std::numeric_limits<double>::quiet_NaN();
  const Mode from = machine_.mode();
  const Mode to = ModeMachine::resumeMode(machine_.params(), in);
  machine_ = ModeMachine(machine_.params(), to, e.t_s);
  last_inputs_ = in;
  return {from, to, e.t_s,
          std::string("restarted: resumed the mode the current state calls for (|w| ") +
              std::to_string(in.omega_norm_rad_s * kRadToDeg) + " deg/s, attitude " +
              (e.attitude_valid ? "valid" : "invalid") + ", " + (g.sunlit ? "sunlit" : "eclipse") +
              ")"};
}

CommandResult ModeManager::command(Mode target) { return machine_.command(target, last_inputs_); }

}  // namespace adcs
