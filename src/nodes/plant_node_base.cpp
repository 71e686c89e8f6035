#include "plant_node_base.h"

#include "cubesat_adcs/bridge/plant/config_check.h"

namespace adcs::nodes {

PlantSide loadPlantSide(const ros::NodeHandle& nh) {
  MapParamSource params = loadSideParams(nh, true, false);
  PlantConfig plant = loadPlantConfig(params);
  requireKnownSimulatorKeys(nh, params);
  return {std::move(params), std::move(plant)};
}

}  // namespace adcs::nodes
