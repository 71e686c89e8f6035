// In-memory ParamSource: what the YAML and ROS sources flatten to, and what unit tests
// use to build configurations by hand. Keys are full '/'-separated paths of leaves.
#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "cubesat_adcs/core/config/param_source.h"

namespace adcs {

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

 private:
  const Value& find(const std::string& key, const char* expected) const;
  std::map<std::string, Value> values_;
  std::string base_;
};

}  // namespace adcs
