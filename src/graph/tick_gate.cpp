#include "cubesat_adcs/graph/tick_gate.h"

#include <stdexcept>
#include <string>

namespace adcs {

void TickGate::check(long k) const {
  if (k <= last_) {
    throw std::invalid_argument("header.stamp: tick " + std::to_string(k) +
                                " is stale or repeated (last accepted " + std::to_string(last_) +
                                ")");
  }
  if (last_ >= 0 && k > last_ + kMaxLead) {
    throw std::invalid_argument("header.stamp: tick " + std::to_string(k) +
                                " is in the future (last accepted " + std::to_string(last_) + ")");
  }
}

}  // namespace adcs
