// The node base of ground support (mission_monitor, mission_recorder): NodeBase with both
// sides' configurations (it may read sim/* and fsw/*; it is neither side), the whole
// configuration checked, and every conversion.
#pragma once

#include <string>
#include <utility>

#include "cubesat_adcs/bridge/ground/msg_conversions.h"
#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "node_base.h"

namespace adcs::nodes {

/// A ground node's configuration, loaded and checked (loadGroundSide).
struct GroundSide {
  MapParamSource params;
  PlantConfig plant;
  OnboardConfig onboard;
};
/// Both views from the parameter server, loaded and validated, then every key checked
/// (requireKnownGroundKeys). Throws ConfigError naming the key.
GroundSide loadGroundSide(const ros::NodeHandle& nh);

class GroundNodeBase : public NodeBase {
 protected:
  /// Throws ConfigError naming the key.
  GroundNodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name)
      : GroundNodeBase(nh, pnh, std::move(name), loadGroundSide(nh)) {}

  const PlantConfig& plant() const { return plant_; }
  const OnboardConfig& onboard() const { return onboard_; }

 private:
  GroundNodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name, GroundSide side)
      : NodeBase(nh, pnh, std::move(name), std::move(side.params), side.plant),
        plant_(std::move(side.plant)),
        onboard_(std::move(side.onboard)) {}

  PlantConfig plant_;
  OnboardConfig onboard_;
};

}  // namespace adcs::nodes
