#include "cubesat_adcs/bridge/plant/config_check.h"

#include <set>
#include <string>
#include <vector>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/bridge/ros_param_source.h"
#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "cubesat_adcs/core/plant/plant_config.h"

namespace adcs {

namespace {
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

void requireKnownSimulatorKeys(const ros::NodeHandle& nh, const MapParamSource& params) {
  std::vector<std::string> subtrees;
  MapParamSource config = params;
  try {
    MapParamSource all = loadSideParams(nh, true, true);
    loadPlantConfig(all);
    loadOnboardConfig(all);
    config = std::move(all);
  } catch (const std::exception&) {
    subtrees.emplace_back(configSideName(ConfigSide::kPlant));
  }
  addOverridesOutsideTheNamespaces(nh, config);
  requireKnownNodeKeys(std::move(config), subtrees);
}

}  // namespace adcs
