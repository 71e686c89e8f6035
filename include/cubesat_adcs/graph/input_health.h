// What a node's input gate accepted and rejected, and the stale-input watchdog's verdict,
// without ROS (graph plumbing, adcs_graph_plumbing): the node base counts into it and
// publishes its report as the "inputs" diagnostic; the truth's Lockstep reads the counts of
// its command input.
#pragma once

#include <string>

#include "cubesat_adcs/core/common/status_report.h"

namespace adcs {

struct InputHealth {
  long accepted = 0;
  long rejected = 0;
  long untrusted = 0;  ///< messages from a publisher other than the configured one
  std::string last_error;
  std::string last_untrusted;
  double last_input_wall_s = 0.0;  ///< 0: nothing received yet
  bool stale = false;              ///< set by the watchdog
  double stale_for_s = 0.0;
  /// The "inputs" diagnostic: ERROR when stale, WARN after a rejection, else OK.
  StatusReport report() const;

  /// Counts a rejected message; returns "<what>: <why>" (now last_error).
  const std::string& countRejected(const std::string& what, const std::string& why);
  /// Counts a message from `publisher` on `topic` that was not the configured publisher.
  void countUntrusted(const std::string& topic, const std::string& publisher);
  /// What the stale-input watchdog saw at wall time now_s.
  enum class Watch { kQuiet, kFresh, kBecameStale, kStillStale, kBack };
  /// The watchdog at wall time now_s: stale once nothing arrived for more than after_s
  /// (kQuiet, never stale, until the first input).
  Watch watch(double now_s, double after_s);
};

}  // namespace adcs
