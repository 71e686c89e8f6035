// What every node shares: the lockstep clock mapping (tick <-> ROS time), message <->
// core conversions with validation, the configuration loader, and the start-up handshake.
// This is the only place where ROS messages meet core types.
#pragma once

#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Vector3.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <boost/array.hpp>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs::nodes {

/// A message field that failed validation; the message names the field.
class BadMessage : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Sim time <-> ROS time: ROS time = epoch (UNIX) + k * dt for tick k. Times inside the
/// nodes are always k * dt, the same doubles as the headless runner uses.
class TickClock {
 public:
  TickClock(double epoch_unix_s, double dt_s);
  ros::Time stamp(long k) const;
  /// Tick index of a stamp; throws BadMessage when it is not on the tick grid.
  long tickOf(const ros::Time& stamp) const;
  double time_s(long k) const { return k * dt_; }
  double dt_s() const { return dt_; }

 private:
  std::int64_t epoch_ns_;
  std::int64_t dt_ns_;
  double dt_;
};

/// The configuration from the parameter server (namespaces loaded by roslaunch from
/// config/*.yaml); the base directory is the global parameter "adcs/config_dir".
/// Throws ConfigError naming the key.
MapParamSource loadRosConfig(const ros::NodeHandle& nh);

/// Build the TickClock from the configuration (mission/epoch_utc, control_period_s).
TickClock makeTickClock(const ParamSource& config);

/// Everything a node reads from the configuration, loaded and validated once.
struct NodeConfig {
  MapParamSource source;
  PlantConfig plant;
  FlightConfig flight;
  TickClock clock;
};
NodeConfig loadNodeConfig(const ros::NodeHandle& nh);

geometry_msgs::Vector3 toMsg(const Vec3& v);
/// Throws BadMessage naming `field` when a component is not finite.
Vec3 fromMsg(const geometry_msgs::Vector3& v, const char* field);
boost::array<double, 9> toArray(const Mat3& A);
/// Row-major 9 numbers -> DCM; throws BadMessage naming `field` when not a rotation.
Mat3 dcmFromArray(const boost::array<double, 9>& a, const char* field);
geometry_msgs::Quaternion orientationMsg(const Mat3& A_BN);

/// Announces on the latched topic "adcs/ready" that this node's inputs are all connected
/// (each subscriber sees at least one publisher); the truth node starts ticking when every
/// required node has announced.
class ReadyAnnouncer {
 public:
  ReadyAnnouncer(ros::NodeHandle& nh, std::string name, std::vector<ros::Subscriber> inputs);
  bool ready() const { return announced_; }

 private:
  void check(const ros::WallTimerEvent&);
  std::string name_;
  std::vector<ros::Subscriber> inputs_;
  ros::Publisher pub_;
  ros::WallTimer timer_;
  bool announced_ = false;
};

/// Run `body`; on an exception print it naming the node and return false (for main()).
bool reportStartupError(const std::string& node, const std::function<void()>& body);

}  // namespace adcs::nodes
