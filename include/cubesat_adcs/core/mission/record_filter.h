// What the mission recorder keeps, without ROS: the bag profiles and their rates, the ticks
// of a 1 Hz (sim time) series and the diagnostic statuses worth a line in the bag.
// test_lockstep checks them; which topic a profile records at which rate is the bridge's
// recordPlan (it knows the names).
#pragma once

#include <map>
#include <string>

namespace adcs {

/// What goes into a bag (README "Bags"): every topic at every tick, the default selection,
/// or only what the analysis cannot do without.
enum class RecordProfile { kFull, kDefault, kMinimal };
/// "full", "default" or "minimal"; otherwise throws std::invalid_argument saying so.
RecordProfile parseRecordProfile(const std::string& name);

/// How a topic is recorded: every message, one per second of sim time (onWholeSecond), a
/// status when it changes (StatusChangeFilter), or not at all.
enum class RecordRate { kEvery, kOneHertz, kOnChange, kNever };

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
