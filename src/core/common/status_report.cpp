#include "cubesat_adcs/core/common/status_report.h"

#include <stdexcept>

namespace adcs {

StatusReport InputHealth::report() const {
  StatusReport r;
  if (stale) {
    std::ostringstream os;
    os.precision(1);
    os << std::fixed << "inputs stale: nothing received for " << stale_for_s << " s (wall clock)";
    r = StatusReport(StatusReport::Level::kError, os.str());
  } else if (rejected != 0 || untrusted != 0) {
    r = StatusReport(StatusReport::Level::kWarn, untrusted != 0
                                                     ? "ignored messages from untrusted publishers"
                                                     : "rejected malformed input messages");
  } else {
    r = StatusReport(StatusReport::Level::kOk, "inputs ok");
  }
  r.add("accepted messages", accepted)
      .add("rejected messages", rejected)
      .add("untrusted messages", untrusted)
      .add("last rejection", last_error.empty() ? "none" : last_error)
      .add("last untrusted publisher", last_untrusted.empty() ? "none" : last_untrusted)
      .add("stale", stale);
  return r;
}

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
