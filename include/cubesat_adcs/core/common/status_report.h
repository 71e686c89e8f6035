// A component's health as the core states it, without ROS: a level, a one-line summary and
// named values. The nodes publish it as a diagnostic_msgs/DiagnosticStatus (node_base), so
// what a status says is decided and tested in the core, next to the state it describes.
#pragma once

#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace adcs {

struct StatusReport {
  enum class Level { kOk, kWarn, kError };
  Level level = Level::kOk;
  std::string summary;
  std::vector<std::pair<std::string, std::string>> values;

  StatusReport() = default;
  StatusReport(Level l, std::string s) : level(l), summary(std::move(s)) {}

  /// Appends `key: value`; bools read True/False, numbers as an ostream prints them.
  template <class T>
  StatusReport& add(const std::string& key, const T& value) {
    if constexpr (std::is_same_v<T, bool>) {
      values.emplace_back(key, value ? "True" : "False");
    } else if constexpr (std::is_convertible_v<T, std::string>) {
      values.emplace_back(key, std::string(value));
    } else {
      std::ostringstream os;
      os << value;
      values.emplace_back(key, os.str());
    }
    return *this;
  }
  /// The value of `key` ("" when absent), for tests.
  std::string value(const std::string& key) const {
    for (const auto& [k, v] : values) {
      if (k == key) return v;
    }
    return "";
  }
};

/// What a node's input gate accepted and rejected, and the stale-input watchdog's verdict.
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

/// Gates one input's ticks: each accepted tick is newer than the last accepted one and at
/// most kMaxLead after it (the reference is the input's own last tick, not a node's clock:
/// under load a node's sim clock can lag the data by tens of ticks).
class TickGate {
 public:
  static constexpr long kMaxLead = 1000;
  /// Throws std::invalid_argument naming header.stamp when tick k may not be accepted.
  void check(long k) const;
  void accepted(long k) { last_ = k; }

 private:
  long last_ = -1;
};

}  // namespace adcs
