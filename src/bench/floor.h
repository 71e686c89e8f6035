// The middleware-floor nodes of floor_nodelets.cpp, for the standalone executables.
#pragma once

#include <ros/node_handle.h>

#include <memory>

namespace adcs::floor {

class FloorNode {
 public:
  virtual ~FloorNode() = default;
  virtual int exitCode() const { return 0; }
};

std::unique_ptr<FloorNode> makeFloorHop(ros::NodeHandle nh, ros::NodeHandle pnh);
std::unique_ptr<FloorNode> makeFloorDriver(ros::NodeHandle nh, ros::NodeHandle pnh);

}  // namespace adcs::floor
