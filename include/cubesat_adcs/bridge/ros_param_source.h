// ParamSource over the ROS parameter server: the same loaders and validation as the YAML
// files, for parameters that roslaunch loaded from config/*.yaml.
#pragma once

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <string>

#include "cubesat_adcs/core/common/map_param_source.h"

namespace adcs {

/// Reads the whole subtree under each top-level key once (getParam of a namespace) into a
/// MapParamSource; errors name the key. `base_directory` resolves relative file names
/// (the package's config directory).
class RosParamSource : public MapParamSource {
 public:
  /// An absent namespace adds nothing (the loaders then name the first key they miss, as for
  /// the YAML files). Throws ConfigError naming the key of an unsupported value, worded as the
  /// YAML reader words it (makeList, refuseDateTime).
  RosParamSource(const ros::NodeHandle& nh, const std::vector<std::string>& namespaces,
                 const std::string& base_directory);

 private:
  void add(const std::string& key, const XmlRpc::XmlRpcValue& value);
};

/// The configuration of one side of the graph from the parameter server: the namespaces of
/// the plant's view and/or the flight software's (names.h) and each side's optional override
/// tree; relative file names resolve in /adcs/config_dir. Throws ConfigError naming the key.
MapParamSource loadSideParams(const ros::NodeHandle& nh, bool plant, bool onboard);

/// What a node's configuration check covers: the flight software's own keys only (as on a
/// separate computer), the whole configuration from the simulator side, or (ground support,
/// which loads both sides) all of it.
enum class NodeConfigReach { kFlightSoftware, kSimulator, kGround };

/// Refuses the configuration keys no loader reads (an unknown key, a misspelt override) with
/// the message adcs_sim gives (requireKnownKeys after both loaders). A flight-software node
/// checks what only the flight software reads: its overrides (onboard/...) and its own
/// sections (estimator, control, allocation). Simulator and ground nodes check the whole
/// configuration; a simulator node loads the flight software's view for this, and when that
/// view does not load (the flight-software nodes report why) it checks only its own overrides
/// (plant/...). `params` is the node's configuration with its loaders' reads. Throws
/// ConfigError.
void requireKnownNodeKeys(const ros::NodeHandle& nh, NodeConfigReach reach,
                          const MapParamSource& params);

}  // namespace adcs
