#include "fsw_node_base.h"

namespace adcs::nodes {

FswSide loadFswSide(const ros::NodeHandle& nh) {
  MapParamSource params = loadSideParams(nh, false, true);
  OnboardConfig onboard = loadOnboardConfig(params);
  requireKnownFlightSoftwareKeys(params);
  return {std::move(params), std::move(onboard)};
}

}  // namespace adcs::nodes
