// The node base of the flight software (estimator, mode_manager, allocator): NodeBase with
// the on-board configuration only (the nominal values with onboard/... on top), checked as a
// computer of its own would check it, and the flight software's conversions. Nothing here
// reaches the plant: test_repository checks that no flight-software node includes a plant
// header, directly or through this one, and that their executables link nothing of the plant.
#pragma once

#include <string>
#include <utility>

#include "cubesat_adcs/bridge/fsw/msg_conversions.h"
#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "node_base.h"

namespace adcs::nodes {

/// A flight-software node's configuration, loaded and checked (loadFswSide).
struct FswSide {
  MapParamSource params;
  OnboardConfig onboard;
};
/// The flight software's view from the parameter server (never plant/...), loaded and
/// validated, then its own keys checked (requireKnownFlightSoftwareKeys). Throws ConfigError
/// naming the key.
FswSide loadFswSide(const ros::NodeHandle& nh);

class FswNodeBase : public NodeBase {
 protected:
  /// Throws ConfigError naming the key.
  FswNodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name)
      : FswNodeBase(nh, pnh, std::move(name), loadFswSide(nh)) {}

  const OnboardConfig& onboard() const { return onboard_; }

 private:
  FswNodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name, FswSide side)
      : NodeBase(nh, pnh, std::move(name), std::move(side.params), side.onboard),
        onboard_(std::move(side.onboard)) {}

  OnboardConfig onboard_;
};

}  // namespace adcs::nodes
