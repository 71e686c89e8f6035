// In-memory ParamSource: what the YAML and ROS sources flatten to, and what unit tests
// use to build configurations by hand. Keys are full '/'-separated paths of leaves.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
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

/// A configuration as one tree of leaves. It records every key a loader asks for (has, get*),
/// so that after loading requireKnownKeys can refuse the leaves nobody reads: a side view
/// (sideView) records into the configuration it was made from, under its side; a copy starts
/// with a copy of the keys read so far.
class MapParamSource : public ParamSource {
 public:
  using Value =
      std::variant<double, bool, std::string, std::vector<double>, std::vector<std::string>>;

  explicit MapParamSource(std::string base_directory = ".") : base_(std::move(base_directory)) {}
  /// A copy starts with a copy of the keys read so far and records apart from the original.
  MapParamSource(const MapParamSource& other);
  MapParamSource& operator=(const MapParamSource& other);
  MapParamSource(MapParamSource&&) = default;
  MapParamSource& operator=(MapParamSource&&) = default;
  ~MapParamSource() override = default;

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

  /// Every key asked for so far, as written in this configuration: the keys read from it
  /// directly, the keys its plant view read (and "plant/<key>", the override that would have
  /// replaced each) and likewise for its on-board view.
  std::set<std::string> knownKeys() const;

 private:
  friend MapParamSource sideView(const MapParamSource& all, ConfigSide side);
  // The keys asked for, per side; guarded, as a const configuration may be read from several
  // threads.
  struct Reads {
    Reads() = default;
    Reads(const Reads& other);
    Reads& operator=(const Reads&) = delete;
    mutable std::mutex mutex;
    std::set<std::string> direct, plant, onboard;
  };

  const Value& find(const std::string& key, const char* expected) const;
  void noteRead(const std::string& key) const;
  std::map<std::string, Value> values_;
  std::string base_;
  std::map<std::string, std::string> origin_;  ///< key -> where it was written (overrides)
  /// The side of a view (sideView), whose reads go to the configuration it was made from.
  std::optional<ConfigSide> view_side_;
  /// Shared with the views; null only in a moved-from configuration, which records nothing.
  std::shared_ptr<Reads> reads_ = std::make_shared<Reads>();
};

const char* configSideName(ConfigSide side);  ///< "plant" | "onboard"

/// The configuration as one side sees it: every leaf outside plant/ and onboard/, then the
/// side's own overrides leaf by leaf (a leaf "plant/a/b" replaces "a/b"). Error messages name
/// an overridden key as written ("plant/a/b").
MapParamSource sideView(const MapParamSource& all, ConfigSide side);

/// One list leaf from its elements as a reader found them (the YAML files, the parameter
/// server), so that both word a bad list alike: all numbers or all strings (an empty list is a
/// list of numbers). Any other mix, a boolean, or an element that is not a scalar (nullopt) is a
/// ConfigError "<key>: a list must hold only numbers or only strings".
MapParamSource::Value makeList(const std::string& key,
                               const std::vector<std::optional<MapParamSource::Value>>& items);

/// The error both readers give for a date or time (an unquoted YAML timestamp): "<key>: a date
/// or time is not a configuration value (quote it to make it a string)".
[[noreturn]] void refuseDateTime(const std::string& key);

/// Refuse the leaves of `config` that no loader asked for (config.knownKeys()), after the
/// loaders ran: throws ConfigError "<key>: unknown key (did you mean <closest known key>?)",
/// one such clause per unknown leaf joined by "; ", keys as written (an override
/// "plant/spacecraft/mass_kgg"). Only leaves under the top-level names `subtrees` are checked,
/// every leaf when it is empty.
void requireKnownKeys(const MapParamSource& config, const std::vector<std::string>& subtrees = {});

/// Every leaf as a "key: value" line (YAML flow values), sorted by key: what a run used,
/// for the bag's metadata and a campaign's stored inputs.
std::string toText(const MapParamSource& config);

/// Every leaf as one flat JSON object {"a/b": value, ...} (numbers, booleans, strings, lists).
std::string toJson(const MapParamSource& config);

}  // namespace adcs
