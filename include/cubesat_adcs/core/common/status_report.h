// A component's health as the core states it, without ROS: a level, a one-line summary and
// named values. The nodes publish it as a diagnostic_msgs/DiagnosticStatus (node_base), so
// what a status says is decided and tested in the core, next to the state it describes. (The
// node base's own input health, a graph matter, is graph/input_health.h.)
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

}  // namespace adcs
