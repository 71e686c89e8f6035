#include "cubesat_adcs/bridge/msg_conversions.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/core/common/frames.h"
#include "cubesat_adcs/core/common/rotations.h"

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
using FaultMsg = cubesat_adcs::InjectFault::Request;
static_assert(static_cast<int>(FaultKind::JET_STUCK_OFF) == FaultMsg::JET_STUCK_OFF);
static_assert(static_cast<int>(FaultKind::JET_STUCK_ON) == FaultMsg::JET_STUCK_ON);
static_assert(static_cast<int>(FaultKind::WHEEL_FAILED) == FaultMsg::WHEEL_FAILED);
static_assert(static_cast<int>(FaultKind::STAR_TRACKER_BLACKOUT) ==
              FaultMsg::STAR_TRACKER_BLACKOUT);
static_assert(static_cast<int>(FaultKind::GYRO_BIAS_STEP) == FaultMsg::GYRO_BIAS_STEP);
using StatusMsg = cubesat_adcs::MissionStatus;
static_assert(static_cast<int>(RunState::kWaiting) == StatusMsg::WAITING);
static_assert(static_cast<int>(RunState::kRunning) == StatusMsg::RUNNING);
static_assert(static_cast<int>(RunState::kComplete) == StatusMsg::COMPLETE);
static_assert(static_cast<int>(RunState::kAborted) == StatusMsg::ABORTED);
using RecorderMsg = cubesat_adcs::RecorderStatus;
static_assert(static_cast<int>(RecordState::kRecording) == RecorderMsg::RECORDING);
static_assert(static_cast<int>(RecordState::kFailed) == RecorderMsg::FAILED);
static_assert(static_cast<int>(RecordState::kClosed) == RecorderMsg::CLOSED);
// The record window must leave every queue of the graph room to spare (lockstep.h).
static_assert(2 * kMaxRecordWindowTicks <= names::kTickQueue);
using EstimateMsg = cubesat_adcs::AttitudeEstimate;
static_assert(static_cast<int>(AttitudeSource::NONE) == EstimateMsg::SOURCE_NONE);
static_assert(static_cast<int>(AttitudeSource::STAR_TRACKER) == EstimateMsg::SOURCE_STAR_TRACKER);
static_assert(static_cast<int>(AttitudeSource::GYRO_PROPAGATION) ==
              EstimateMsg::SOURCE_GYRO_PROPAGATION);

namespace {
double finite(double x, const std::string& field) {
  if (!std::isfinite(x)) throw BadMessage(field + ": not finite");
  return x;
}
Vec4 fromArray4(const boost::array<double, 4>& a, const std::string& field) {
  const Vec4 v(a[0], a[1], a[2], a[3]);
  if (!v.allFinite()) throw BadMessage(field + ": non-finite element");
  return v;
}
boost::array<double, 4> toArray4(const Vec4& v) { return {v(0), v(1), v(2), v(3)}; }
/// A geometry_msgs type with fields x, y, z (Point, Vector3) from a vector.
template <class M>
M xyzMsg(const Vec3& v) {
  M m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}
geometry_msgs::Point toPoint(const Vec3& v) { return xyzMsg<geometry_msgs::Point>(v); }
/// The tick of header.stamp and its time; BadMessage when off the grid.
double timeOf(const std_msgs::Header& h, const TickClock& clock, long* tick = nullptr) {
  const long k = clock.tickOf(h.stamp);
  if (tick != nullptr) *tick = k;
  return clock.time_s(k);
}
std_msgs::Header header(const ros::Time& stamp, const char* frame) {
  std_msgs::Header h;
  h.stamp = stamp;
  h.frame_id = frame;
  return h;
}
}  // namespace

geometry_msgs::Vector3 toMsg(const Vec3& v) { return xyzMsg<geometry_msgs::Vector3>(v); }

Vec3 fromMsg(const geometry_msgs::Vector3& m, const std::string& field) {
  const Vec3 v(m.x, m.y, m.z);
  if (!v.allFinite()) throw BadMessage(field + ": non-finite component");
  return v;
}

Vec3 unitFromMsg(const geometry_msgs::Vector3& m, const std::string& field) {
  const Vec3 v = fromMsg(m, field);
  if (std::abs(v.norm() - 1.0) > 1e-6) throw BadMessage(field + ": not a unit vector");
  return v;
}

boost::array<double, 9> toArray(const Mat3& A) {
  boost::array<double, 9> a{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[static_cast<std::size_t>(3 * i + j)] = A(i, j);
  }
  return a;
}

Mat3 dcmFromArray(const boost::array<double, 9>& a, const std::string& field) {
  Mat3 A;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) A(i, j) = a[static_cast<std::size_t>(3 * i + j)];
  }
  if (!A.allFinite()) throw BadMessage(field + ": non-finite element");
  if (!isRotation(A, 1e-6)) throw BadMessage(field + ": not a rotation matrix");
  return A;
}

geometry_msgs::Quaternion orientationMsg(const Mat3& A_BN) {
  const Eigen::Quaterniond q = orientationQuaternion(A_BN);
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

// ------------------------------------------------------------------ plant side
cubesat_adcs::TruthState toMsg(const TruthSample& t, const ros::Time& stamp) {
  cubesat_adcs::TruthState s;
  s.header = header(stamp, names::kFrameEci);
  s.tick = static_cast<std::uint64_t>(t.tick);
  s.A_BN = toArray(t.state.A_BN);
  s.omega_BN_B = toMsg(t.state.omega_BN_B);
  s.h_rw = toArray4(t.state.h_rw_Nms);
  s.propellant_used = t.state.propellant_used_kg;
  const EnvironmentSample& e = t.environment;
  s.r_N = toPoint(e.orbit.r_N);
  s.v_N = toMsg(e.orbit.v_N);
  s.true_anomaly = e.orbit.true_anomaly_rad;
  s.sun_dir_N = toMsg(e.sun_dir_N);
  s.lit_fraction = e.lit_fraction;
  s.b_N = toMsg(e.b_N_T);
  s.gmst = e.gmst_rad;
  s.H_N = toMsg(t.H_N_Nms);
  s.star_tracker_blackout = t.sensor_faults.star_tracker_blackout;
  s.gyro_bias_fault_B = toMsg(t.sensor_faults.gyro_bias_rad_s);
  return s;
}

TruthSample fromMsg(const cubesat_adcs::TruthState& m, const TickClock& clock) {
  TruthSample t;
  t.t_s = timeOf(m.header, clock, &t.tick);
  if (m.tick != static_cast<std::uint64_t>(t.tick)) {
    throw BadMessage("tick: " + std::to_string(m.tick) + " disagrees with header.stamp (tick " +
                     std::to_string(t.tick) + ")");
  }
  t.state.t_s = t.t_s;
  t.state.A_BN = dcmFromArray(m.A_BN, "A_BN");
  t.state.omega_BN_B = fromMsg(m.omega_BN_B, "omega_BN_B");
  t.state.h_rw_Nms = fromArray4(m.h_rw, "h_rw");
  if (!(std::isfinite(m.propellant_used) && m.propellant_used >= 0.0)) {
    throw BadMessage("propellant_used: must be finite and non-negative");
  }
  t.state.propellant_used_kg = m.propellant_used;
  EnvironmentSample& e = t.environment;
  e.t_s = t.t_s;
  e.orbit.r_N = Vec3(m.r_N.x, m.r_N.y, m.r_N.z);
  if (!e.orbit.r_N.allFinite()) throw BadMessage("r_N: non-finite component");
  if (e.orbit.r_N.norm() < 6.0e6) throw BadMessage("r_N: inside the Earth");
  e.orbit.radius_m = e.orbit.r_N.norm();
  e.orbit.v_N = fromMsg(m.v_N, "v_N");
  e.orbit.true_anomaly_rad = finite(m.true_anomaly, "true_anomaly");
  e.sun_dir_N = unitFromMsg(m.sun_dir_N, "sun_dir_N");
  if (!(m.lit_fraction >= 0.0 && m.lit_fraction <= 1.0)) {
    throw BadMessage("lit_fraction: outside [0, 1]");
  }
  e.lit_fraction = m.lit_fraction;
  e.b_N_T = fromMsg(m.b_N, "b_N");
  e.gmst_rad = finite(m.gmst, "gmst");
  t.H_N_Nms = fromMsg(m.H_N, "H_N");
  t.sensor_faults.star_tracker_blackout = m.star_tracker_blackout;
  t.sensor_faults.gyro_bias_rad_s = fromMsg(m.gyro_bias_fault_B, "gyro_bias_fault_B");
  return t;
}

cubesat_adcs::Disturbances disturbancesMsg(const TruthSample& t, const ros::Time& stamp) {
  cubesat_adcs::Disturbances d;
  d.header = header(stamp, names::kFrameBody);
  d.gravity_gradient = toMsg(t.disturbances.gg_B);
  d.drag = toMsg(t.disturbances.ad_B);
  d.magnetic = toMsg(t.disturbances.mf_B);
  d.srp = toMsg(t.disturbances.srp_B);
  d.total = toMsg(t.disturbances.total_B());
  d.density = t.environment.density_kg_m3;
  d.gust_N = toMsg(t.environment.gust_N);
  return d;
}

namespace {

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent,
                                          const std::string& child, const Mat3& A_child_parent,
                                          const Vec3& origin_parent) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation = toMsg(origin_parent);
  t.transform.rotation = orientationMsg(A_child_parent);
  return t;
}

/// A frame whose x axis is `x_B`, for drawing jets and wheels: rows are the frame's axes.
Mat3 frameWithX(const Vec3& x_B) {
  const Vec3 x = x_B.normalized();
  const Vec3 helper = std::abs(x.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 y = helper.cross(x).normalized();
  Mat3 A;
  A.row(0) = x.transpose();
  A.row(1) = y.transpose();
  A.row(2) = x.cross(y).transpose();
  return A;
}

}  // namespace

std::vector<geometry_msgs::TransformStamped> frameTransforms(const TruthSample& t,
                                                             const ros::Time& stamp) {
  const Mat3 L = A_LN(t.environment.orbit.r_N, t.environment.orbit.v_N);
  const Vec3& r_N = t.environment.orbit.r_N;
  return {transform(stamp, names::kFrameEci, names::kFrameEcef, A_EN(t.environment.gmst_rad),
                    Vec3::Zero()),
          transform(stamp, names::kFrameEci, names::kFrameLvlh, L, r_N),
          transform(stamp, names::kFrameEci, names::kFrameSun,
                    A_SN(t.environment.sun_dir_N, L.row(1).transpose()), r_N),
          transform(stamp, names::kFrameEci, names::kFrameBody, t.state.A_BN, r_N)};
}

std::vector<geometry_msgs::TransformStamped> staticFrameTransforms(const PlantConfig& plant,
                                                                   const ros::Time& stamp) {
  std::vector<geometry_msgs::TransformStamped> frames;
  frames.push_back(transform(stamp, names::kFrameBody, names::kFrameStarTracker,
                             plant.star_tracker.A_BS.transpose(), Vec3::Zero()));
  for (std::size_t j = 0; j < 4; ++j) {
    const std::string n = std::to_string(j + 1);
    frames.push_back(transform(stamp, names::kFrameBody, names::kFrameJetPrefix + n,
                               frameWithX(plant.jets.direction_B[j]), plant.jets.position_B[j]));
    const Vec3 axis = plant.wheels.A_rw.col(static_cast<int>(j));
    frames.push_back(transform(stamp, names::kFrameBody, names::kFrameWheelPrefix + n,
                               frameWithX(axis), 0.03 * axis));
  }
  return frames;
}

// ------------------------------------------------------------------ sensors, actuators
sensor_msgs::Imu toMsg(const GyroMeasurement& g, const ros::Time& stamp, double sigma_rad_s) {
  sensor_msgs::Imu imu;
  imu.header = header(stamp, names::kFrameBody);
  imu.orientation_covariance[0] = -1.0;          // REP 145: no orientation
  imu.linear_acceleration_covariance[0] = -1.0;  // no accelerometer
  imu.angular_velocity = toMsg(g.omega_B_rad_s);
  for (std::size_t i = 0; i < 3; ++i)
    imu.angular_velocity_covariance[4 * i] = sigma_rad_s * sigma_rad_s;
  return imu;
}

GyroMeasurement fromMsg(const sensor_msgs::Imu& m) {
  GyroMeasurement g;
  g.omega_B_rad_s = fromMsg(m.angular_velocity, "angular_velocity");
  fromMsg(m.linear_acceleration, "linear_acceleration");
  const Eigen::Vector4d q(m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w);
  if (!q.allFinite()) throw BadMessage("orientation: non-finite component");
  const std::pair<const boost::array<double, 9>*, const char*> covariances[] = {
      {&m.orientation_covariance, "orientation_covariance"},
      {&m.angular_velocity_covariance, "angular_velocity_covariance"},
      {&m.linear_acceleration_covariance, "linear_acceleration_covariance"}};
  for (const auto& [cov, name] : covariances) {
    for (double c : *cov) finite(c, name);
  }
  return g;
}

cubesat_adcs::StarTrackerMeasurement toMsg(const StarTrackerMeasurement& s,
                                           const ros::Time& stamp) {
  cubesat_adcs::StarTrackerMeasurement m;
  m.header = header(stamp, names::kFrameStarTracker);
  m.valid = s.valid;
  m.sun_in_fov = s.sun_in_fov;
  m.earth_in_fov = s.earth_in_fov;
  for (std::size_t i = 0; i < kStarsPerSample; ++i) {
    m.v_N[i] = toMsg(s.v_N[i]);
    m.s_B[i] = toMsg(s.s_B[i]);
  }
  return m;
}

StarTrackerMeasurement fromMsg(const cubesat_adcs::StarTrackerMeasurement& m) {
  StarTrackerMeasurement s;
  s.valid = m.valid;
  s.sun_in_fov = m.sun_in_fov;
  s.earth_in_fov = m.earth_in_fov;
  for (std::size_t i = 0; i < kStarsPerSample; ++i) {
    // A valid sample carries unit vectors; an invalid one zeros (checked finite only).
    s.v_N[i] = m.valid ? unitFromMsg(m.v_N[i], "v_N") : fromMsg(m.v_N[i], "v_N");
    s.s_B[i] = m.valid ? unitFromMsg(m.s_B[i], "s_B") : fromMsg(m.s_B[i], "s_B");
  }
  return s;
}

cubesat_adcs::WheelMeasurement toMsg(const WheelMeasurement& w, const ros::Time& stamp) {
  cubesat_adcs::WheelMeasurement m;
  m.header = header(stamp, names::kFrameBody);
  m.h_rw = toArray4(w.h_rw_Nms);
  return m;
}

WheelMeasurement fromMsg(const cubesat_adcs::WheelMeasurement& m) {
  WheelMeasurement w;
  w.h_rw_Nms = fromArray4(m.h_rw, "h_rw");
  return w;
}

cubesat_adcs::ActuatorCommand toMsg(const ActuatorCommand& c, const ros::Time& stamp) {
  cubesat_adcs::ActuatorCommand m;
  m.header = header(stamp, names::kFrameBody);
  for (std::size_t j = 0; j < 4; ++j) m.jet_on[j] = c.jet_on[j];
  m.h_dot_rw = toArray4(c.h_dot_rw_Nm);
  m.jet_torque_B = toMsg(c.T_jets_B);
  m.delivered_torque_B = toMsg(c.T_p_B);
  m.propellant_rate = c.propellant_rate_kg_s;
  m.latch_valve_open = c.latch_valve_open;
  return m;
}

ActuatorCommand fromMsg(const cubesat_adcs::ActuatorCommand& m) {
  ActuatorCommand c;
  for (std::size_t j = 0; j < 4; ++j) c.jet_on[j] = m.jet_on[j];
  c.h_dot_rw_Nm = fromArray4(m.h_dot_rw, "h_dot_rw");
  c.T_jets_B = fromMsg(m.jet_torque_B, "jet_torque_B");
  c.T_p_B = fromMsg(m.delivered_torque_B, "delivered_torque_B");
  if (!(std::isfinite(m.propellant_rate) && m.propellant_rate >= 0.0)) {
    throw BadMessage("propellant_rate: must be finite and non-negative");
  }
  c.propellant_rate_kg_s = m.propellant_rate;
  c.latch_valve_open = m.latch_valve_open;
  return c;
}

// ------------------------------------------------------------------ flight software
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

// ------------------------------------------------------------------ diagnostics
void toMsg(const StatusReport& r, diagnostic_msgs::DiagnosticStatus& status) {
  using diagnostic_msgs::DiagnosticStatus;
  status.level = r.level == StatusReport::Level::kOk     ? DiagnosticStatus::OK
                 : r.level == StatusReport::Level::kWarn ? DiagnosticStatus::WARN
                                                         : DiagnosticStatus::ERROR;
  status.message = r.summary;
  status.values.clear();
  for (const auto& [key, value] : r.values) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = value;
    status.values.push_back(kv);
  }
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

// ------------------------------------------------------------------ faults
Fault fromMsg(const cubesat_adcs::InjectFault::Request& req) {
  if (req.kind > FaultMsg::GYRO_BIAS_STEP) {
    throw std::invalid_argument("kind: unknown fault kind " + std::to_string(req.kind));
  }
  Fault f;
  f.kind = static_cast<FaultKind>(req.kind);
  f.unit = req.unit;
  f.start_s = req.start;
  f.duration_s = req.duration == 0.0 ? std::numeric_limits<double>::infinity() : req.duration;
  f.bias_rad_s = Vec3(req.gyro_bias.x, req.gyro_bias.y, req.gyro_bias.z);
  validate(f);
  return f;
}

cubesat_adcs::InjectFault::Request toMsg(const Fault& f) {
  cubesat_adcs::InjectFault::Request req;
  req.kind = static_cast<std::uint8_t>(f.kind);
  req.unit = static_cast<std::uint8_t>(f.unit);
  req.start = f.start_s;
  req.duration = std::isfinite(f.duration_s) ? f.duration_s : 0.0;
  req.gyro_bias = toMsg(f.bias_rad_s);
  return req;
}

cubesat_adcs::InjectFault::Response faultReply(const std::optional<Fault>& scheduled,
                                               const std::string& refusal) {
  cubesat_adcs::InjectFault::Response res;
  res.accepted = scheduled.has_value();
  res.start = scheduled ? scheduled->start_s : 0.0;
  res.reason = scheduled ? "scheduled: " + scheduled->describe() : refusal;
  return res;
}

rosgraph_msgs::Clock clockMsg(const ros::Time& stamp) {
  rosgraph_msgs::Clock c;
  c.clock = stamp;
  return c;
}

cubesat_adcs::MissionStatus toMsg(const RunStatus& s, const ros::Time& stamp) {
  cubesat_adcs::MissionStatus m;
  m.header.stamp = stamp;
  m.state = static_cast<std::uint8_t>(s.state);
  m.reason = s.reason;
  m.ticks_done = static_cast<std::uint64_t>(s.ticks_done);
  m.ticks_total = static_cast<std::uint64_t>(s.ticks_total);
  m.commands_held = static_cast<std::uint64_t>(s.commands_held);
  m.commands_rejected = static_cast<std::uint64_t>(s.commands_rejected);
  m.commands_untrusted = static_cast<std::uint64_t>(s.commands_untrusted);
  m.commands_late = static_cast<std::uint64_t>(s.commands_late);
  m.realtime_factor = s.realtime_factor;
  m.recorded = s.recorded;
  m.ticks_recorded = static_cast<std::uint64_t>(std::max(0L, s.ticks_recorded));
  m.record_wait_s = s.record_wait_s;
  if (s.pacing) {
    m.jitter_p50_us = s.pacing->jitter_p50_us;
    m.jitter_p99_us = s.pacing->jitter_p99_us;
    m.jitter_max_us = s.pacing->jitter_max_us;
    m.ticks_started_late = static_cast<std::uint64_t>(s.pacing->ticks_started_late);
    m.degraded = s.pacing->degraded;
    m.degraded_reason = s.pacing->degraded_reason;
  }
  return m;
}

geometry_msgs::TransformStamped estimateTransform(const AttitudeEstimate& e, const Vec3& r_N,
                                                  const ros::Time& stamp) {
  return transform(stamp, names::kFrameEci, names::kFrameBodyEstimate, e.A_BN, r_N);
}

cubesat_adcs::MissionMetadata metadataMsg(const PlantConfig& plant, const MapParamSource& params,
                                          const std::string& actuators,
                                          const std::string& software_version,
                                          const ros::Time& stamp) {
  cubesat_adcs::MissionMetadata m;
  m.header.stamp = stamp;
  m.software_version = software_version;
  m.epoch_utc = plant.mission.epoch_utc;
  m.control_period = plant.mission.control_period_s;
  m.duration = plant.duration_s();
  m.orbit_period = plant.orbitPeriod_s();
  m.seed = plant.mission.seed;
  m.actuators = actuators;
  m.wheel_max_momentum = plant.wheels.max_momentum_Nms;
  m.jet_thrust = plant.jets.thrust_N;
  m.plant_config_yaml = toText(sideView(params, ConfigSide::kPlant));
  m.onboard_config_yaml = toText(sideView(params, ConfigSide::kOnboard));
  return m;
}

cubesat_adcs::RecorderStatus toMsg(const RecordLedger& ledger, long final_tick,
                                   const std::string& bag, const TickClock& clock) {
  const RecordProgress p = ledger.progress();
  cubesat_adcs::RecorderStatus m;
  m.header.stamp = clock.stamp(std::max(0L, p.through));
  m.state = static_cast<std::uint8_t>(p.state);
  m.recorded_through = p.through;
  m.final_tick = final_tick;
  m.bag = bag;
  m.reason = p.reason;
  m.messages_written = static_cast<std::uint64_t>(ledger.written());
  m.messages_refused = static_cast<std::uint64_t>(ledger.refused());
  for (const auto& [topic, t] : ledger.topics()) {
    m.topics.push_back(topic);
    m.written.push_back(static_cast<std::uint64_t>(t.written));
    m.refused.push_back(static_cast<std::uint64_t>(t.untrusted));
    m.ticks_missing.push_back(static_cast<std::uint64_t>(t.missing));
  }
  return m;
}

RecordProgress fromMsg(const cubesat_adcs::RecorderStatus& m) {
  if (m.state > RecorderMsg::CLOSED) {
    throw BadMessage("state: unknown value " + std::to_string(m.state));
  }
  if (m.recorded_through < -1 || m.recorded_through > m.final_tick) {
    throw BadMessage("recorded_through: " + std::to_string(m.recorded_through) +
                     " outside -1..final_tick (" + std::to_string(m.final_tick) + ")");
  }
  const std::size_t n = m.topics.size();
  if (m.written.size() != n || m.refused.size() != n || m.ticks_missing.size() != n) {
    throw BadMessage("topics, written, refused, ticks_missing: arrays of different sizes");
  }
  RecordProgress p;
  p.state = static_cast<RecordState>(m.state);
  p.through = m.recorded_through;
  p.reason = m.reason;
  return p;
}

ros::Time headerStamp(const topic_tools::ShapeShifter& m) {
  std::vector<std::uint8_t> buf(m.size());
  ros::serialization::OStream out(buf.data(), static_cast<std::uint32_t>(buf.size()));
  m.write(out);
  if (buf.size() < 12) return ros::Time();
  std::uint32_t secs = 0, nsecs = 0;
  std::memcpy(&secs, buf.data() + 4, 4);
  std::memcpy(&nsecs, buf.data() + 8, 4);
  return ros::Time(secs, nsecs);
}

// ---- estimator health
using HealthMsg = cubesat_adcs::EstimatorHealth;
static_assert(static_cast<int>(EstimatorType::kWahba) == HealthMsg::TYPE_WAHBA);
static_assert(static_cast<int>(EstimatorType::kMekf) == HealthMsg::TYPE_MEKF);

cubesat_adcs::EstimatorHealth toMsg(const EstimatorHealth& h, const ros::Time& stamp) {
  HealthMsg m;
  m.header = header(stamp, names::kFrameEci);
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

namespace {
double nonNegative(double x, const std::string& field) {
  if (!(finite(x, field) >= 0.0)) throw BadMessage(field + ": negative");
  return x;
}
}  // namespace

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

}  // namespace adcs::bridge
