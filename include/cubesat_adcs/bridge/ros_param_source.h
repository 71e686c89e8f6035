// ParamSource over the ROS parameter server: the same loaders and validation as the YAML
// files, for parameters that roslaunch loaded from config/*.yaml. Common to both sides of the
// graph; the simulator nodes' check of the whole configuration is in
// bridge/plant/config_check.h.
#pragma once

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <string>
#include <vector>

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

/// Refuses the configuration keys no loader reads (an unknown key, a misspelt override) with
/// the message adcs_sim gives (requireKnownKeys after both loaders): `config` is a node's
/// configuration with its loaders' reads, `subtrees` the top-level names checked (empty:
/// all of them). The estimator node's private parameters, which sit among the configuration's
/// leaves, are not configuration keys. Throws ConfigError.
void requireKnownNodeKeys(MapParamSource config, const std::vector<std::string>& subtrees);
/// A flight-software node's check: what only the flight software reads, its overrides
/// (onboard/...) and its own sections (estimator, control, allocation), as on a separate
/// computer. `params` is the node's configuration (loadSideParams(nh, false, true)) after
/// loadOnboardConfig. Throws ConfigError.
void requireKnownFlightSoftwareKeys(const MapParamSource& params);
/// A ground node's check (it loads both sides): the whole configuration. Throws ConfigError.
void requireKnownGroundKeys(const MapParamSource& params);

}  // namespace adcs
