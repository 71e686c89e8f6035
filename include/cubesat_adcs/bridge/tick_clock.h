// Sim time <-> ROS time of the lockstep graph: ROS time = epoch (UNIX) + k * dt for tick k.
// Times inside the nodes are always k * dt, the same doubles as the headless runner uses.
#pragma once

#include <ros/time.h>

#include <cstdint>
#include <stdexcept>

namespace adcs::bridge {

/// A message field that failed validation; the message names the field.
class BadMessage : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class TickClock {
 public:
  /// Throws ConfigError when dt_s is below 1 ns.
  TickClock(double epoch_unix_s, double dt_s);
  ros::Time stamp(long k) const;
  /// Tick index of a stamp; throws BadMessage naming header.stamp when it is not on the grid.
  long tickOf(const ros::Time& stamp) const;
  double time_s(long k) const { return k * dt_; }
  double dt_s() const { return dt_; }

 private:
  std::int64_t epoch_ns_;
  std::int64_t dt_ns_;
  double dt_;
};

}  // namespace adcs::bridge
