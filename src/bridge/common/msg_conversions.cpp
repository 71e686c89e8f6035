#include "cubesat_adcs/bridge/common/msg_conversions.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/core/common/rotations.h"

namespace adcs::bridge {

// ------------------------------------------------------------------ fields, headers
double finite(double x, const std::string& field) {
  if (!std::isfinite(x)) throw BadMessage(field + ": not finite");
  return x;
}

UnitCounts unitCounts(const JetSet& jets, const WheelSet& wheels) {
  return {jets.direction_B.size(), static_cast<std::size_t>(wheels.A_rw.cols())};
}

void checkLength(std::size_t size, std::size_t expected, const std::string& field) {
  if (size != expected) {
    throw BadMessage(field + ": " + std::to_string(size) + " elements, the configuration has " +
                     std::to_string(expected));
  }
}

namespace {
/// The core holds 4 units (Vec4, std::array<bool, 4>) until issue 25 generalises it; a
/// configuration of another count cannot be built today.
constexpr std::size_t kCoreUnits = 4;
void checkCoreHolds(std::size_t units, const std::string& field) {
  if (units != kCoreUnits) {
    throw std::logic_error(field + ": the core holds " + std::to_string(kCoreUnits) +
                           " units, the configuration has " + std::to_string(units));
  }
}
}  // namespace

Vec4 unitsFromMsg(const std::vector<double>& a, std::size_t units, const std::string& field) {
  checkLength(a.size(), units, field);
  checkCoreHolds(units, field);
  const Vec4 v(a[0], a[1], a[2], a[3]);
  if (!v.allFinite()) throw BadMessage(field + ": non-finite element");
  return v;
}

std::vector<double> toMsgArray(const Vec4& v) { return {v(0), v(1), v(2), v(3)}; }

std::array<bool, 4> flagsFromMsg(const std::vector<std::uint8_t>& a, std::size_t units,
                                 const std::string& field) {
  checkLength(a.size(), units, field);
  checkCoreHolds(units, field);
  std::array<bool, 4> flags{};
  for (std::size_t i = 0; i < kCoreUnits; ++i) flags[i] = a[i] != 0;
  return flags;
}

std::vector<std::uint8_t> toMsgFlags(const std::array<bool, 4>& flags) {
  return std::vector<std::uint8_t>(flags.begin(), flags.end());
}

namespace {
/// A geometry_msgs type with fields x, y, z (Point, Vector3) from a vector.
template <class M>
M xyzMsg(const Vec3& v) {
  M m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}
}  // namespace

geometry_msgs::Point toPoint(const Vec3& v) { return xyzMsg<geometry_msgs::Point>(v); }

double timeOf(const std_msgs::Header& h, const TickClock& clock, long* tick) {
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

// ------------------------------------------------------------------ sensors, actuators
sensor_msgs::Imu toMsg(const GyroMeasurement& g, const ros::Time& stamp, double sigma_rad_s) {
  sensor_msgs::Imu imu;
  imu.header = header(stamp, names::frame::kBody);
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
  m.header = header(stamp, names::frame::kStarTracker);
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
  m.header = header(stamp, names::frame::kBody);
  m.h_rw = toMsgArray(w.h_rw_Nms);
  return m;
}

WheelMeasurement fromMsg(const cubesat_adcs::WheelMeasurement& m, const UnitCounts& units) {
  WheelMeasurement w;
  w.h_rw_Nms = unitsFromMsg(m.h_rw, units.wheels, "h_rw");
  return w;
}

namespace {
// The hardware command's fields, which ActuatorCommand and ActuationRecord both carry: one
// conversion for both messages.
template <class M>
void commandToMsg(const ActuatorCommand& c, const ros::Time& stamp, M& m) {
  m.header = header(stamp, names::frame::kBody);
  m.jet_on = toMsgFlags(c.jet_on);
  m.h_dot_rw = toMsgArray(c.h_dot_rw_Nm);
  m.latch_valve_open = c.latch_valve_open;
}
template <class M>
ActuatorCommand commandFromMsg(const M& m, const UnitCounts& units) {
  ActuatorCommand c;
  c.jet_on = flagsFromMsg(m.jet_on, units.jets, "jet_on");
  c.h_dot_rw_Nm = unitsFromMsg(m.h_dot_rw, units.wheels, "h_dot_rw");
  c.latch_valve_open = m.latch_valve_open;
  return c;
}
}  // namespace

cubesat_adcs::ActuatorCommand toMsg(const ActuatorCommand& c, const ros::Time& stamp) {
  cubesat_adcs::ActuatorCommand m;
  commandToMsg(c, stamp, m);
  return m;
}

ActuatorCommand fromMsg(const cubesat_adcs::ActuatorCommand& m, const UnitCounts& units) {
  return commandFromMsg(m, units);
}

cubesat_adcs::ActuationRecord recordMsg(const ActuatorCommand& c, const ros::Time& stamp) {
  cubesat_adcs::ActuationRecord m;
  commandToMsg(c, stamp, m);
  m.jet_torque_B = toMsg(c.T_jets_B);
  m.delivered_torque_B = toMsg(c.T_p_B);
  m.propellant_rate = c.propellant_rate_kg_s;
  return m;
}

ActuatorCommand fromMsg(const cubesat_adcs::ActuationRecord& m, const UnitCounts& units) {
  ActuatorCommand c = commandFromMsg(m, units);
  c.T_jets_B = fromMsg(m.jet_torque_B, "jet_torque_B");
  c.T_p_B = fromMsg(m.delivered_torque_B, "delivered_torque_B");
  if (!(std::isfinite(m.propellant_rate) && m.propellant_rate >= 0.0)) {
    throw BadMessage("propellant_rate: must be finite and non-negative");
  }
  c.propellant_rate_kg_s = m.propellant_rate;
  return c;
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

}  // namespace adcs::bridge
