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

}  // namespace adcs
