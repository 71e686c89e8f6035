#include "cubesat_adcs/bridge/ros_param_source.h"

#include <algorithm>
#include <array>
#include <optional>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/core/common/param_source.h"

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
}  // namespace

void requireKnownNodeKeys(MapParamSource config, const std::vector<std::string>& subtrees) {
  for (const char* p : kEstimatorPrivateParams) {
    config.erase(std::string(names::node::kEstimator) + "/" + p);
  }
  requireKnownKeys(config, subtrees);
}

void requireKnownFlightSoftwareKeys(const MapParamSource& params) {
  std::vector<std::string> subtrees = {configSideName(ConfigSide::kOnboard)};
  const auto& plant = names::kPlantNamespaces;
  for (const char* ns : names::kOnboardNamespaces) {
    if (std::find(plant.begin(), plant.end(), std::string(ns)) == plant.end()) {
      subtrees.emplace_back(ns);
    }
  }
  requireKnownNodeKeys(params, subtrees);
}

void requireKnownGroundKeys(const MapParamSource& params) { requireKnownNodeKeys(params, {}); }

}  // namespace adcs
