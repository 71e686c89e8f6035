#include "cubesat_adcs/bridge/fsw/msg_conversions.h"

#include <cmath>
#include <limits>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/core/common/param_table.h"

namespace adcs::bridge {

// The core enums and the message constants are one definition: a change on either side
// that breaks the correspondence does not compile.
// The modes are the registry's too (names.yaml): each mode of it has the same number in
// names::mode, adcs::Mode and ModeStatus.msg, and the core has no other mode.
using ModeMsg = cubesat_adcs::ModeStatus;
#define ADCS_TIE_MODE(NAME, CONSTANT)                                     \
  static_assert(names::mode::CONSTANT == ModeMsg::MODE_##NAME &&          \
                    static_cast<int>(Mode::NAME) == ModeMsg::MODE_##NAME, \
                "mode " #NAME ": names.yaml, adcs::Mode and ModeStatus.msg differ");
ADCS_NAMES_MODES(ADCS_TIE_MODE)
#undef ADCS_TIE_MODE
static_assert(kModeCount == names::mode::kCount && kModeCount == ModeMsg::MODE_SAFE + 1);
using HealthMsg = cubesat_adcs::EstimatorHealth;
static_assert(static_cast<int>(EstimatorType::kWahba) == HealthMsg::TYPE_WAHBA);
static_assert(static_cast<int>(EstimatorType::kMekf) == HealthMsg::TYPE_MEKF);
using DeclarationMsg = cubesat_adcs::FaultDeclaration;
static_assert(static_cast<int>(FaultDeclaration::Kind::kJetStuckOpen) ==
              DeclarationMsg::KIND_JET_STUCK_OPEN);
static_assert(static_cast<int>(FaultDeclaration::Kind::kJetStuckClosed) ==
              DeclarationMsg::KIND_JET_STUCK_CLOSED);
static_assert(static_cast<int>(FaultDeclaration::Kind::kJetNotIsolated) ==
              DeclarationMsg::KIND_JET_NOT_ISOLATED);
static_assert(static_cast<int>(FaultDeclaration::Kind::kWheelFailed) ==
              DeclarationMsg::KIND_WHEEL_FAILED);
using TorqueMsg = cubesat_adcs::TorqueCommand;
static_assert(static_cast<int>(PointingTarget::NONE) == TorqueMsg::TARGET_NONE);
static_assert(static_cast<int>(PointingTarget::SUN) == TorqueMsg::TARGET_SUN);
static_assert(static_cast<int>(PointingTarget::LVLH) == TorqueMsg::TARGET_LVLH);
using EstimateMsg = cubesat_adcs::AttitudeEstimate;
static_assert(static_cast<int>(AttitudeSource::NONE) == EstimateMsg::SOURCE_NONE);
static_assert(static_cast<int>(AttitudeSource::STAR_TRACKER) == EstimateMsg::SOURCE_STAR_TRACKER);
static_assert(static_cast<int>(AttitudeSource::GYRO_PROPAGATION) ==
              EstimateMsg::SOURCE_GYRO_PROPAGATION);

// ------------------------------------------------------------------ flight software (fsw/*)
cubesat_adcs::AttitudeEstimate toMsg(const AttitudeEstimate& e, const ros::Time& stamp) {
  cubesat_adcs::AttitudeEstimate m;
  m.header = header(stamp, names::frame::kEci);
  m.attitude_valid = e.attitude_valid;
  m.source = static_cast<std::uint8_t>(e.attitude_source);
  m.A_BN = toArray(e.A_BN);
  m.orientation = orientationMsg(e.A_BN);
  m.omega_BN_B = toMsg(e.omega_BN_B);
  m.omega_gyro_B = toMsg(e.omega_gyro_B);
  m.disturbance_B = toMsg(e.d_est_B);
  m.time_since_fix = std::isfinite(e.time_since_fix_s) ? e.time_since_fix_s : -1.0;
  m.gyro_bias_B = toMsg(e.gyro_bias_B);
  m.attitude_covariance = toArray(e.attitude_covariance_rad2);
  m.torque_residual_B = toMsg(e.torque_residual_B);
  m.torque_residual_bound = e.torque_residual_bound_Nm;
  return m;
}

AttitudeEstimate fromMsg(const cubesat_adcs::AttitudeEstimate& m, const TickClock& clock) {
  AttitudeEstimate e;
  e.t_s = timeOf(m.header, clock);
  e.attitude_valid = m.attitude_valid;
  if (m.source > EstimateMsg::SOURCE_GYRO_PROPAGATION) {
    throw BadMessage("source: unknown value " + std::to_string(m.source));
  }
  e.attitude_source = static_cast<AttitudeSource>(m.source);
  // An invalid estimate carries the identity; either way A_BN must be a rotation.
  e.A_BN = dcmFromArray(m.A_BN, "A_BN");
  if (!m.attitude_valid) e.A_BN = Mat3::Identity();
  const Eigen::Vector4d q(m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w);
  if (!q.allFinite() || std::abs(q.norm() - 1.0) > 1e-6) {
    throw BadMessage("orientation: not a unit quaternion");
  }
  e.omega_BN_B = fromMsg(m.omega_BN_B, "omega_BN_B");
  e.omega_gyro_B = fromMsg(m.omega_gyro_B, "omega_gyro_B");
  e.d_est_B = fromMsg(m.disturbance_B, "disturbance_B");
  finite(m.time_since_fix, "time_since_fix");
  e.time_since_fix_s =
      m.time_since_fix < 0.0 ? std::numeric_limits<double>::infinity() : m.time_since_fix;
  e.gyro_bias_B = fromMsg(m.gyro_bias_B, "gyro_bias_B");
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      e.attitude_covariance_rad2(i, j) =
          finite(m.attitude_covariance[static_cast<std::size_t>(3 * i + j)], "attitude_covariance");
    }
  }
  if ((e.attitude_covariance_rad2 - e.attitude_covariance_rad2.transpose()).cwiseAbs().maxCoeff() >
          1e-12 * (1.0 + e.attitude_covariance_rad2.cwiseAbs().maxCoeff()) ||
      e.attitude_covariance_rad2.diagonal().minCoeff() < 0.0) {
    throw BadMessage("attitude_covariance: not symmetric with a non-negative diagonal");
  }
  e.torque_residual_B = fromMsg(m.torque_residual_B, "torque_residual_B");
  e.torque_residual_bound_Nm = finite(m.torque_residual_bound, "torque_residual_bound");
  if (e.torque_residual_bound_Nm < 0.0) throw BadMessage("torque_residual_bound: negative");
  return e;
}

geometry_msgs::TransformStamped estimateTransform(const AttitudeEstimate& e, const Vec3& r_N,
                                                  const ros::Time& stamp) {
  return transform(stamp, names::frame::kEci, names::frame::kBodyEstimate, e.A_BN, r_N);
}

cubesat_adcs::TorqueCommand toMsg(const TorqueCommand& c, const ros::Time& stamp) {
  cubesat_adcs::TorqueCommand m;
  m.header = header(stamp, names::frame::kBody);
  m.mode = static_cast<std::uint8_t>(c.mode);
  m.torque_B = toMsg(c.T_c_B);
  m.actuators = toMsg(c.actuators);
  m.desaturate = c.desaturate;
  m.target = static_cast<std::uint8_t>(c.target);
  m.A_TN = toArray(c.A_TN);
  m.error_angle = c.error_angle_rad;
  m.sunlit = c.sunlit;
  m.pericenter_crossed = c.pericenter_crossed;
  return m;
}

TorqueCommand fromMsg(const cubesat_adcs::TorqueCommand& m, const TickClock& clock) {
  TorqueCommand c;
  c.t_s = timeOf(m.header, clock);
  c.mode = modeFromMsg(m.mode, "mode");
  c.T_c_B = fromMsg(m.torque_B, "torque_B");
  c.actuators = actuatorsFromMsg(m.actuators, "actuators");
  c.desaturate = m.desaturate;
  c.target = targetFromMsg(m.target, "target");
  c.A_TN = dcmFromArray(m.A_TN, "A_TN");
  // NaN means "no error known" (no target, or no attitude yet); else an angle in [0, pi].
  if (!std::isnan(m.error_angle) && !(m.error_angle >= 0.0 && m.error_angle <= kPi + 1e-9)) {
    throw BadMessage("error_angle: must be in [0, pi] rad or NaN");
  }
  c.error_angle_rad = m.error_angle;
  c.sunlit = m.sunlit;
  c.pericenter_crossed = m.pericenter_crossed;
  return c;
}

cubesat_adcs::FaultStatus toMsg(const FaultStatus& s, const ros::Time& stamp) {
  cubesat_adcs::FaultStatus m;
  m.header.stamp = stamp;
  m.jet_fault_detected = s.jet_fault_detected;
  m.jet_fault_pending = s.jet_fault_pending;
  m.jet_stuck_open = toMsgFlags(s.jet_stuck_open);
  m.jet_stuck_closed = toMsgFlags(s.jet_stuck_closed);
  m.wheel_failed = toMsgFlags(s.wheel_failed);
  m.jet_fault_not_isolated = s.jet_fault_not_isolated;
  m.residual = s.residual_Nm;
  m.residual_bound = s.bound_Nm;
  m.threshold = s.threshold_Nm;
  for (const FaultDeclaration& d : s.declared) {
    cubesat_adcs::FaultDeclaration md;
    md.kind = static_cast<std::uint8_t>(d.kind);
    md.unit = static_cast<std::uint8_t>(d.unit);
    md.t = d.t_s;
    md.residual = d.residual_Nm;
    md.text = d.text;
    m.declared.push_back(md);
  }
  return m;
}

namespace {
double nonNegative(double x, const std::string& field) {
  if (!(std::isfinite(x) && x >= 0.0)) throw BadMessage(field + ": must be finite and >= 0");
  return x;
}
FaultDeclaration declarationFromMsg(const cubesat_adcs::FaultDeclaration& m,
                                    const std::string& field) {
  if (m.kind > DeclarationMsg::KIND_WHEEL_FAILED) {
    throw BadMessage(field + ".kind: not a FaultDeclaration.KIND_*");
  }
  FaultDeclaration d;
  d.kind = static_cast<FaultDeclaration::Kind>(m.kind);
  const bool any_unit = d.kind == FaultDeclaration::Kind::kJetNotIsolated;
  if (any_unit ? m.unit > 4 : (m.unit < 1 || m.unit > 4)) {
    throw BadMessage(field + ".unit: must be 1..4 (0 for an unisolated jet fault)");
  }
  d.unit = m.unit;
  d.t_s = nonNegative(m.t, field + ".t");
  d.residual_Nm = nonNegative(m.residual, field + ".residual");
  d.text = m.text;
  return d;
}
}  // namespace

cubesat_adcs::EstimatorHealth toMsg(const EstimatorHealth& h, const ros::Time& stamp) {
  HealthMsg m;
  m.header = header(stamp, names::frame::kEci);
  m.estimator_type = static_cast<std::uint8_t>(h.type);
  m.source = static_cast<std::uint8_t>(h.attitude_source);
  m.star_sample_tested = h.star_sample_tested;
  m.nis = h.nis;
  m.nis_threshold = h.nis_threshold;
  m.window_mean_nis = h.window_mean_nis;
  m.window_mean_bound = h.window_mean_bound;
  m.window_fill = static_cast<std::uint32_t>(h.window_fill);
  m.accepted_samples = h.accepted_samples;
  m.rejected_samples = h.rejected_samples;
  m.bias_change_events = h.bias_change_events;
  m.rejected_fixes = h.rejected_fixes;
  return m;
}

EstimatorHealth fromMsg(const cubesat_adcs::EstimatorHealth& m, const TickClock& clock) {
  EstimatorHealth h;
  h.t_s = timeOf(m.header, clock);
  if (m.estimator_type > HealthMsg::TYPE_MEKF) {
    throw BadMessage("estimator_type: unknown value " + std::to_string(m.estimator_type));
  }
  h.type = static_cast<EstimatorType>(m.estimator_type);
  if (m.source > EstimateMsg::SOURCE_GYRO_PROPAGATION) {
    throw BadMessage("source: unknown value " + std::to_string(m.source));
  }
  h.attitude_source = static_cast<AttitudeSource>(m.source);
  h.star_sample_tested = m.star_sample_tested;
  h.nis = nonNegative(m.nis, "nis");
  h.nis_threshold = nonNegative(m.nis_threshold, "nis_threshold");
  h.window_mean_nis = nonNegative(m.window_mean_nis, "window_mean_nis");
  h.window_mean_bound = nonNegative(m.window_mean_bound, "window_mean_bound");
  const Bounds window = Bounds::integers(0, kMaxChangeWindowSamples);
  if (!window.contains(m.window_fill)) {
    throw BadMessage("window_fill: " + window.violation(m.window_fill));
  }
  h.window_fill = static_cast<int>(m.window_fill);
  h.accepted_samples = m.accepted_samples;
  h.rejected_samples = m.rejected_samples;
  h.bias_change_events = m.bias_change_events;
  h.rejected_fixes = m.rejected_fixes;
  return h;
}

FaultStatus fromMsg(const cubesat_adcs::FaultStatus& m, const TickClock& clock,
                    const UnitCounts& units) {
  FaultStatus s;
  s.t_s = timeOf(m.header, clock);
  s.jet_fault_detected = m.jet_fault_detected;
  s.jet_fault_pending = m.jet_fault_pending;
  s.jet_stuck_open = flagsFromMsg(m.jet_stuck_open, units.jets, "jet_stuck_open");
  s.jet_stuck_closed = flagsFromMsg(m.jet_stuck_closed, units.jets, "jet_stuck_closed");
  s.wheel_failed = flagsFromMsg(m.wheel_failed, units.wheels, "wheel_failed");
  s.jet_fault_not_isolated = m.jet_fault_not_isolated;
  s.residual_Nm = nonNegative(m.residual, "residual");
  s.bound_Nm = nonNegative(m.residual_bound, "residual_bound");
  s.threshold_Nm = nonNegative(m.threshold, "threshold");
  for (std::size_t i = 0; i < m.declared.size(); ++i) {
    s.declared.push_back(declarationFromMsg(m.declared[i], "declared[" + std::to_string(i) + "]"));
  }
  return s;
}

cubesat_adcs::ModeStatus toMsg(const ModeChange& c, const TickClock& clock) {
  cubesat_adcs::ModeStatus m;
  m.header.stamp = clock.stamp(std::lround(c.transition.t_s / clock.dt_s()));
  m.previous_mode = static_cast<std::uint8_t>(c.transition.from);
  m.mode = static_cast<std::uint8_t>(c.transition.to);
  m.mode_name = modeName(c.transition.to);
  m.reason = c.transition.reason;
  m.commanded = c.commanded;
  return m;
}

ModeChange fromMsg(const cubesat_adcs::ModeStatus& m, const TickClock& clock) {
  return {{modeFromMsg(m.previous_mode, "previous_mode"), modeFromMsg(m.mode, "mode"),
           clock.time_s(clock.tickOf(m.header.stamp)), m.reason},
          m.commanded != 0};
}

cubesat_adcs::GetStatus::Response statusMsg(const ModeStage& stage, const TickClock& clock) {
  cubesat_adcs::GetStatus::Response res;
  res.status = toMsg(stage.lastChange(), clock);
  res.time_in_mode = stage.manager().machine().timeInMode(stage.lastTime_s());
  res.error_angle = stage.lastErrorAngle_rad();
  res.ticks = static_cast<std::uint64_t>(stage.ticks());
  return res;
}

// ------------------------------------------------------------------ enums
Mode modeFromMsg(std::uint8_t value, const std::string& field) {
  if (value >= kModeCount) throw BadMessage(field + ": unknown mode " + std::to_string(value));
  return static_cast<Mode>(value);
}

PointingTarget targetFromMsg(std::uint8_t value, const std::string& field) {
  if (value > TorqueMsg::TARGET_LVLH) {
    throw BadMessage(field + ": unknown target " + std::to_string(value));
  }
  return static_cast<PointingTarget>(value);
}

ActuatorConfig actuatorsFromMsg(std::uint8_t value, const std::string& field) {
  if (value == TorqueMsg::ACTUATORS_JETS) return ActuatorConfig::kJets;
  if (value == TorqueMsg::ACTUATORS_WHEELS_AND_JETS) return ActuatorConfig::kWheelsAndJets;
  throw BadMessage(field + ": unknown actuator set " + std::to_string(value));
}

std::uint8_t toMsg(ActuatorConfig a) {
  return a == ActuatorConfig::kJets ? TorqueMsg::ACTUATORS_JETS
                                    : TorqueMsg::ACTUATORS_WHEELS_AND_JETS;
}

}  // namespace adcs::bridge
