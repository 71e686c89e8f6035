// What the mission recorder keeps of a decimated topic, without ROS: the ticks of a 1 Hz
// (sim time) series and the diagnostic statuses worth a line in the bag. test_lockstep
// checks both.
#pragma once

#include <map>
#include <string>

namespace adcs {

/// True on the ticks a 1 Hz decimation keeps: every round(1 / dt_s)-th, starting at 0.
bool onWholeSecond(long tick, double dt_s);

/// Keeps a status when its level or message changed since the last kept one of that name,
/// else once per `period_s` of sim time.
class StatusChangeFilter {
 public:
  explicit StatusChangeFilter(double period_s = 60.0) : period_s_(period_s) {}
  /// Call for each status of an array; true when this one is to be kept (and remembers it).
  bool keep(const std::string& name, int level, const std::string& message, double t_s);

 private:
  struct Last {
    int level = -1;
    std::string message;
    double t_s = -1e300;
  };
  double period_s_;
  std::map<std::string, Last> last_;
};

}  // namespace adcs
