// The simulator nodes' check of the configuration keys (truth, gyro, star tracker): the
// whole configuration, as adcs_sim checks it, with the flight software's view loaded for it.
#pragma once

#include <ros/node_handle.h>

#include "cubesat_adcs/core/common/map_param_source.h"

namespace adcs {

/// Refuses the configuration keys no loader reads, from the simulator side: it loads the
/// flight software's view as well and checks all of the configuration, plus the leaves of
/// the overrides file under a top-level name no side loads; when the flight software's view
/// does not load (the flight-software nodes report why) it checks only the plant's overrides
/// (plant/...). `params` is the node's configuration with its loaders' reads. Throws
/// ConfigError.
void requireKnownSimulatorKeys(const ros::NodeHandle& nh, const MapParamSource& params);

}  // namespace adcs
