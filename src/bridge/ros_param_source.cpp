#include "cubesat_adcs/bridge/ros_param_source.h"

#include <algorithm>

#include "cubesat_adcs/bridge/names.h"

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
                               const std::string& base_directory,
                               const std::vector<std::string>& optional)
    : MapParamSource(base_directory) {
  for (const std::string& ns : namespaces) {
    XmlRpc::XmlRpcValue tree;
    if (!nh.getParam(ns, tree)) {
      throw ConfigError(nh.resolveName(ns) + ": missing parameter namespace (load config/" + ns +
                        ".yaml)");
    }
    add(ns, tree);
  }
  for (const std::string& ns : optional) {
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
      std::vector<double> numbers;
      std::vector<std::string> texts;
      for (int i = 0; i < v.size(); ++i) {
        if (isNumber(v[i])) {
          numbers.push_back(toDouble(v[i]));
        } else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeString) {
          texts.push_back(static_cast<std::string>(v[i]));
        } else {
          throw ConfigError(key + ": lists may hold only numbers or only strings");
        }
      }
      if (!numbers.empty() && !texts.empty()) {
        throw ConfigError(key + ": a list must hold only numbers or only strings");
      }
      if (texts.empty()) {
        set(key, numbers);
      } else {
        set(key, texts);
      }
      return;
    }
    default:
      throw ConfigError(key + ": unsupported parameter type");
  }
}

MapParamSource loadSideParams(const ros::NodeHandle& nh, bool plant, bool onboard) {
  std::string dir;
  if (!nh.getParam(names::kConfigDirParam, dir)) {
    throw ConfigError(std::string(names::kConfigDirParam) +
                      ": missing (the directory of config/*.yaml; launch/config.launch sets it)");
  }
  std::vector<std::string> ns, optional;
  auto add = [&](const auto& list) {
    for (const char* n : list) {
      if (std::find(ns.begin(), ns.end(), n) == ns.end()) ns.emplace_back(n);
    }
  };
  if (plant) {
    add(names::kPlantNamespaces);
    optional.emplace_back(configSideName(ConfigSide::kPlant));
  }
  if (onboard) {
    add(names::kOnboardNamespaces);
    optional.emplace_back(configSideName(ConfigSide::kOnboard));
  }
  return RosParamSource(nh, ns, dir, optional);
}

}  // namespace adcs
