#include "cubesat_adcs/bridge/tick_clock.h"

#include <cmath>
#include <string>

#include "cubesat_adcs/core/common/param_source.h"

namespace adcs::bridge {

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

}  // namespace adcs::bridge
