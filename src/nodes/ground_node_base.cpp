#include "ground_node_base.h"

namespace adcs::nodes {

GroundSide loadGroundSide(const ros::NodeHandle& nh) {
  MapParamSource params = loadSideParams(nh, true, true);
  PlantConfig plant = loadPlantConfig(params);
  OnboardConfig onboard = loadOnboardConfig(params);
  requireKnownGroundKeys(params);
  return {std::move(params), std::move(plant), std::move(onboard)};
}

}  // namespace adcs::nodes
