// Loading the YAML configuration files (config/*.yaml) into a MapParamSource, for the
// headless tools and tests. The ROS nodes read the same files through the parameter server.
#pragma once

#include <string>
#include <vector>

#include "cubesat_adcs/core/common/map_param_source.h"

namespace adcs {

/// Parse one YAML file and add its leaves (keys joined with '/') to `out`, plain scalars typed
/// the YAML 1.1 way as rosparam (PyYAML) types them, so the graph reads the same values:
/// ".nan" is a NaN, "1e-3" text, "yes" true. Throws ConfigError naming the file (and line) on a
/// syntax error or an unsupported value type.
void loadYamlFile(const std::string& path, MapParamSource& out);

/// Every *.yaml file in `dir` (sorted by name), base directory `dir`. Throws ConfigError
/// when the directory holds none or cannot be read.
MapParamSource loadConfigDirectory(const std::string& dir);

}  // namespace adcs
