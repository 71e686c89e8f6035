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
  /// Throws ConfigError naming the first missing namespace or unsupported value. The
  /// `optional` namespaces (the side's override tree, plant/ or onboard/) may be absent.
  RosParamSource(const ros::NodeHandle& nh, const std::vector<std::string>& namespaces,
                 const std::string& base_directory,
                 const std::vector<std::string>& optional = {});

 private:
  void add(const std::string& key, const XmlRpc::XmlRpcValue& value);
};

}  // namespace adcs
