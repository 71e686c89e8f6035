#include "cubesat_adcs/bridge/ros_param_source.h"

#include <algorithm>
#include <array>
#include <optional>
#include <set>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "cubesat_adcs/core/plant/plant_config.h"

namespace adcs {

namespace {
bool isNumber(const XmlRpc::XmlRpcValue& v) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeDouble ||
         v.getType() == XmlRpc::XmlRpcValue::TypeInt;
}
double toDouble(const XmlRpc::XmlRpcValue& v) {
  XmlRpc::XmlRpcValue copy = v;  // the accessors are non-const
  return copy.getType() == XmlRpc::XmlRpcValue::TypeInt
             ? static_cast<double>(static_cast<int>(copy))
             : static_cast<double>(copy);
}
}  // namespace

RosParamSource::RosParamSource(const ros::NodeHandle& nh,
                               const std::vector<std::string>& namespaces,
                               const std::string& base_directory)
    : MapParamSource(base_directory) {
  // An absent namespace is left to the loaders, which name the first key they miss, as they
  // do for the YAML files.
  for (const std::string& ns : namespaces) {
    XmlRpc::XmlRpcValue tree;
    if (nh.getParam(ns, tree)) add(ns, tree);
  }
}

void RosParamSource::add(const std::string& key, const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue v = value;
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct:
      for (auto it = v.begin(); it != v.end(); ++it) add(key + "/" + it->first, it->second);
      return;
    case XmlRpc::XmlRpcValue::TypeDouble:
    case XmlRpc::XmlRpcValue::TypeInt:
      set(key, toDouble(v));
      return;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      set(key, static_cast<bool>(v));
      return;
    case XmlRpc::XmlRpcValue::TypeString:
      set(key, static_cast<std::string>(v));
      return;
    case XmlRpc::XmlRpcValue::TypeArray: {
      std::vector<std::optional<Value>> items;
      for (int i = 0; i < v.size(); ++i) {
        if (isNumber(v[i])) {
          items.emplace_back(toDouble(v[i]));
        } else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeString) {
          items.emplace_back(static_cast<std::string>(v[i]));
        } else {
          items.emplace_back(std::nullopt);
        }
      }
      set(key, makeList(key, items));
      return;
    }
    case XmlRpc::XmlRpcValue::TypeDateTime:
      refuseDateTime(key);
    default:
      throw ConfigError(key + ": unsupported parameter type");
  }
}

MapParamSource loadSideParams(const ros::NodeHandle& nh, bool plant, bool onboard) {
  std::string dir;
  if (!nh.getParam(names::param::kConfigDir, dir)) {
    throw ConfigError(std::string(names::param::kConfigDir) +
                      ": missing (the directory of config/*.yaml; launch/config.launch sets it)");
  }
  std::vector<std::string> ns;
  auto add = [&](const auto& list) {
    for (const char* n : list) {
      if (std::find(ns.begin(), ns.end(), n) == ns.end()) ns.emplace_back(n);
    }
  };
  if (plant) {
    add(names::kPlantNamespaces);
    ns.emplace_back(configSideName(ConfigSide::kPlant));
  }
  if (onboard) {
    add(names::kOnboardNamespaces);
    ns.emplace_back(configSideName(ConfigSide::kOnboard));
  }
  return RosParamSource(nh, ns, dir);
}

namespace {
// The private parameters of the node named "estimator" (NodeBase's ~stale_after_s and its own
// ~command_wait_ticks): its private namespace <ns>/estimator is also the configuration namespace
// estimator, so they sit among the configuration's leaves without being configuration keys.
constexpr std::array<const char*, 2> kEstimatorPrivateParams = {"stale_after_s",
                                                                "command_wait_ticks"};

// The leaves of the overrides file (param::kOverridesFile) under a top-level name that no side
// loads (a misspelt `plnt:`), added to `config` so that requireKnownKeys names them.
void addOverridesOutsideTheNamespaces(const ros::NodeHandle& nh, MapParamSource& config) {
  std::string path;
  if (!nh.getParam(names::param::kOverridesFile, path) || path.empty()) return;
  std::set<std::string> loaded = {configSideName(ConfigSide::kPlant),
                                  configSideName(ConfigSide::kOnboard)};
  loaded.insert(names::kPlantNamespaces.begin(), names::kPlantNamespaces.end());
  loaded.insert(names::kOnboardNamespaces.begin(), names::kOnboardNamespaces.end());
  MapParamSource file;
  loadYamlFile(path, file);
  for (const auto& [key, value] : file.values()) {
    if (loaded.count(key.substr(0, key.find('/'))) == 0) config.set(key, value);
  }
}

}  // namespace

void requireKnownNodeKeys(const ros::NodeHandle& nh, NodeConfigReach reach,
                          const MapParamSource& params) {
  std::vector<std::string> subtrees;
  MapParamSource config = params;
  if (reach == NodeConfigReach::kFlightSoftware) {
    subtrees.emplace_back(configSideName(ConfigSide::kOnboard));
    const auto& plant = names::kPlantNamespaces;
    for (const char* ns : names::kOnboardNamespaces) {
      if (std::find(plant.begin(), plant.end(), std::string(ns)) == plant.end()) {
        subtrees.emplace_back(ns);
      }
    }
  } else if (reach == NodeConfigReach::kSimulator) {
    try {
      MapParamSource all = loadSideParams(nh, true, true);
      loadPlantConfig(all);
      loadOnboardConfig(all);
      config = std::move(all);
    } catch (const std::exception&) {
      subtrees.emplace_back(configSideName(ConfigSide::kPlant));
    }
    addOverridesOutsideTheNamespaces(nh, config);
  }
  for (const char* p : kEstimatorPrivateParams) {
    config.erase(std::string(names::node::kEstimator) + "/" + p);
  }
  requireKnownKeys(config, subtrees);
}

}  // namespace adcs
