// Which topics a bag of each profile holds and how (README "Bags"): the mission recorder's
// plan, in the names of names.h. The rules of each rate are the core's (record_filter.h).
#pragma once

#include <string>
#include <vector>

#include "cubesat_adcs/core/mission/record_filter.h"

namespace adcs::bridge {

struct RecordedTopic {
  std::string name;  ///< as names.h spells it (relative, but for /clock, /tf and the like)
  RecordRate rate;
  bool waited;  ///< published before the first tick: the start-up handshake waits for it
};

/// The topics a bag of `profile` records (none at RecordRate::kNever).
std::vector<RecordedTopic> recordPlan(RecordProfile profile);

}  // namespace adcs::bridge
