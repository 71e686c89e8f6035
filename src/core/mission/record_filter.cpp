#include "cubesat_adcs/core/mission/record_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace adcs {

RecordProfile parseRecordProfile(const std::string& name) {
  if (name == "full") return RecordProfile::kFull;
  if (name == "default") return RecordProfile::kDefault;
  if (name == "minimal") return RecordProfile::kMinimal;
  throw std::invalid_argument("must be full, default or minimal, got '" + name + "'");
}

bool onWholeSecond(long tick, double dt_s) {
  const long per_second = std::max(1L, std::lround(1.0 / dt_s));
  return tick % per_second == 0;
}

bool StatusChangeFilter::keep(const std::string& name, int level, const std::string& message,
                              double t_s) {
  Last& last = last_[name];
  if (last.level == level && last.message == message && t_s - last.t_s < period_s_) return false;
  last.level = level;
  last.message = message;
  last.t_s = t_s;
  return true;
}

}  // namespace adcs
