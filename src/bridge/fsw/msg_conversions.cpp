#include "cubesat_adcs/bridge/fsw/msg_conversions.h"

#include <cmath>
#include <limits>

#include "cubesat_adcs/bridge/names.h"

namespace adcs::bridge {

// The core enums and the message constants are one definition: a change on either side
// that breaks the correspondence does not compile.
using ModeMsg = cubesat_adcs::ModeStatus;
static_assert(static_cast<int>(Mode::DETUMBLE_COARSE) == ModeMsg::MODE_DETUMBLE_COARSE);
static_assert(static_cast<int>(Mode::DETUMBLE_FINE) == ModeMsg::MODE_DETUMBLE_FINE);
static_assert(static_cast<int>(Mode::SLEW) == ModeMsg::MODE_SLEW);
static_assert(static_cast<int>(Mode::SUN_POINTING) == ModeMsg::MODE_SUN_POINTING);
static_assert(static_cast<int>(Mode::EARTH_POINTING) == ModeMsg::MODE_EARTH_POINTING);
static_assert(static_cast<int>(Mode::DESATURATION) == ModeMsg::MODE_DESATURATION);
static_assert(static_cast<int>(Mode::SAFE) == ModeMsg::MODE_SAFE);
static_assert(kModeCount == ModeMsg::MODE_SAFE + 1);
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
  m.header = header(stamp, names::kFrameEci);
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
  return transform(stamp, names::kFrameEci, names::kFrameBodyEstimate, e.A_BN, r_N);
}

cubesat_adcs::TorqueCommand toMsg(const TorqueCommand& c, const ros::Time& stamp) {
  cubesat_adcs::TorqueCommand m;
  m.header = header(stamp, names::kFrameBody);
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
