#include "cubesat_adcs/nodes/common.h"

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/nodes/ros_param_source.h"

namespace adcs::nodes {

TickClock::TickClock(double epoch_unix_s, double dt_s)
    : epoch_ns_(static_cast<std::int64_t>(std::llround(epoch_unix_s * 1e9))),
      dt_ns_(static_cast<std::int64_t>(std::llround(dt_s * 1e9))),
      dt_(dt_s) {
  if (dt_ns_ <= 0) throw ConfigError("mission/control_period_s: must be at least 1 ns");
}

ros::Time TickClock::stamp(long k) const {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(epoch_ns_ + static_cast<std::int64_t>(k) * dt_ns_));
  return t;
}

long TickClock::tickOf(const ros::Time& stamp) const {
  const std::int64_t d = static_cast<std::int64_t>(stamp.toNSec()) - epoch_ns_;
  if (d < 0 || d % dt_ns_ != 0) {
    throw BadMessage("header.stamp " + std::to_string(stamp.toSec()) +
                     " is not on the tick grid of the mission clock");
  }
  return static_cast<long>(d / dt_ns_);
}

MapParamSource loadRosConfig(const ros::NodeHandle& nh) {
  std::string dir;
  if (!nh.getParam("/adcs/config_dir", dir)) {
    throw ConfigError("/adcs/config_dir: missing (the directory of config/*.yaml)");
  }
  return RosParamSource(nh,
                        {"mission", "orbit", "environment", "spacecraft", "actuators", "sensors",
                         "estimator", "control", "allocation"},
                        dir);
}

TickClock makeTickClock(const ParamSource& config) {
  const ParamReader m(config, "mission");
  const UtcJd epoch = [&] {
    try {
      return parseIso8601(m.text("epoch_utc"));
    } catch (const std::invalid_argument& e) {
      m.fail("epoch_utc", e.what());
    }
  }();
  return TickClock(unixSeconds(epoch), m.inRange("control_period_s", 1e-4, 10.0));
}

NodeConfig loadNodeConfig(const ros::NodeHandle& nh) {
  MapParamSource source = loadRosConfig(nh);
  PlantConfig plant = loadPlantConfig(source);
  FlightConfig flight = loadFlightConfig(source);
  TickClock clock = makeTickClock(source);
  return NodeConfig{std::move(source), std::move(plant), std::move(flight), clock};
}

geometry_msgs::Vector3 toMsg(const Vec3& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

Vec3 fromMsg(const geometry_msgs::Vector3& m, const char* field) {
  const Vec3 v(m.x, m.y, m.z);
  if (!v.allFinite()) throw BadMessage(std::string(field) + ": non-finite component");
  return v;
}

boost::array<double, 9> toArray(const Mat3& A) {
  boost::array<double, 9> a{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[static_cast<std::size_t>(3 * i + j)] = A(i, j);
  }
  return a;
}

Mat3 dcmFromArray(const boost::array<double, 9>& a, const char* field) {
  Mat3 A;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) A(i, j) = a[static_cast<std::size_t>(3 * i + j)];
  }
  if (!A.allFinite()) throw BadMessage(std::string(field) + ": non-finite element");
  if (!isRotation(A, 1e-6)) throw BadMessage(std::string(field) + ": not a rotation matrix");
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

ReadyAnnouncer::ReadyAnnouncer(ros::NodeHandle& nh, std::string name,
                               std::vector<ros::Subscriber> inputs)
    : name_(std::move(name)), inputs_(std::move(inputs)) {
  pub_ = nh.advertise<std_msgs::String>("adcs/ready", 1, true);
  timer_ = nh.createWallTimer(ros::WallDuration(0.05), &ReadyAnnouncer::check, this);
}

void ReadyAnnouncer::check(const ros::WallTimerEvent&) {
  for (const ros::Subscriber& s : inputs_) {
    if (s.getNumPublishers() == 0) return;
  }
  std_msgs::String m;
  m.data = name_;
  pub_.publish(m);
  announced_ = true;
  timer_.stop();
}

bool reportStartupError(const std::string& node, const std::function<void()>& body) {
  try {
    body();
    return true;
  } catch (const std::exception& e) {
    ROS_FATAL("%s: cannot start: %s", node.c_str(), e.what());
    return false;
  }
}

}  // namespace adcs::nodes
