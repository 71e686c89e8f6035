#include "cubesat_adcs/graph/input_health.h"

#include <sstream>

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

const std::string& InputHealth::countRejected(const std::string& what, const std::string& why) {
  ++rejected;
  last_error = what + ": " + why;
  return last_error;
}

void InputHealth::countUntrusted(const std::string& topic, const std::string& publisher) {
  ++untrusted;
  last_untrusted = publisher + " on " + topic;
}

InputHealth::Watch InputHealth::watch(double now_s, double after_s) {
  if (last_input_wall_s <= 0.0) return Watch::kQuiet;  // not started: the handshake waits
  const bool was_stale = stale;
  stale_for_s = now_s - last_input_wall_s;
  stale = stale_for_s > after_s;
  if (stale) return was_stale ? Watch::kStillStale : Watch::kBecameStale;
  return was_stale ? Watch::kBack : Watch::kFresh;
}

}  // namespace adcs
