// In-memory ParamSource: what the YAML and ROS sources flatten to, and what unit tests
// use to build configurations by hand. Keys are full '/'-separated paths of leaves.
#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "cubesat_adcs/core/common/param_source.h"

namespace adcs {

/// The two sides of the hardware-in-the-loop split read the same nominal configuration
/// (config/*.yaml: mission, orbit, spacecraft, ...) with their own overrides on top: the
/// truth the subtree "plant/..." and the flight software the subtree "onboard/..." (e.g.
/// plant/spacecraft/inertia_kgm2 disperses the true inertia while the flight software keeps
/// its nominal on-board value). Neither side sees the other's overrides.
enum class ConfigSide { kPlant, kOnboard };


class MapParamSource : public ParamSource {
 public:
  using Value = std::variant<double, bool, std::string, std::vector<double>, std::vector<std::string>>;

  explicit MapParamSource(std::string base_directory = ".") : base_(std::move(base_directory)) {}

  void set(const std::string& key, Value value) { values_[key] = std::move(value); }
  void erase(const std::string& key) { values_.erase(key); }
  /// Remove every leaf at or below key.
  void eraseTree(const std::string& key);
  const std::map<std::string, Value>& values() const { return values_; }

  bool has(const std::string& key) const override;
  double getDouble(const std::string& key) const override;
  std::vector<double> getDoubleList(const std::string& key) const override;
  std::string getString(const std::string& key) const override;
  bool getBool(const std::string& key) const override;
  std::vector<std::string> getStringList(const std::string& key) const override;
  std::vector<std::string> childKeys(const std::string& key) const override;
  std::string baseDirectory() const override { return base_; }
  std::string describeKey(const std::string& key) const override;

 private:
  friend MapParamSource sideView(const MapParamSource& all, ConfigSide side);

  const Value& find(const std::string& key, const char* expected) const;
  std::map<std::string, Value> values_;
  std::string base_;
  std::map<std::string, std::string> origin_;  ///< key -> where it was written (overrides)
};

const char* configSideName(ConfigSide side);  ///< "plant" | "onboard"

/// The configuration as one side sees it: every leaf outside plant/ and onboard/, then the
/// side's own overrides leaf by leaf (a leaf "plant/a/b" replaces "a/b"). Error messages name
/// an overridden key as written ("plant/a/b").
MapParamSource sideView(const MapParamSource& all, ConfigSide side);

/// Every leaf as a "key: value" line (YAML flow values), sorted by key: what a run used,
/// for the bag's metadata and a campaign's stored inputs.
std::string toText(const MapParamSource& config);

/// Every leaf as one flat JSON object {"a/b": value, ...} (numbers, booleans, strings, lists).
std::string toJson(const MapParamSource& config);

}  // namespace adcs
