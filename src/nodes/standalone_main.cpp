// Standalone entry point of one node (one process each, the HIL picture). The node is chosen
// at compile time (ADCS_NODE_NAME from CMakeLists.txt, its name in names.h). A configuration
// error stops the process with a message naming the parameter and exit status 1; otherwise
// the exit status is the node's (truth_dynamics: 3 when the mission was aborted).
#include <ros/ros.h>

#include <cstdio>

#include "node_base.h"

int main(int argc, char** argv) {
  // Line-buffered output, so progress and transitions reach a log file as they happen.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, ADCS_NODE_NAME);
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<adcs::nodes::NodeBase> node;
  try {
    node = adcs::nodes::nodeFactories().at(ADCS_NODE_NAME)(nh, pnh);
  } catch (const std::exception& e) {
    adcs::nodes::reportStartupFailure(ADCS_NODE_NAME, e.what());
    return 1;
  }
  ros::spin();
  const int status = node->exitCode();
  node.reset();
  return status;
}
