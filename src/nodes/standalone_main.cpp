// Standalone entry point of one node (one process each, the HIL picture). The node class
// is chosen at compile time (ADCS_NODE_CLASS, ADCS_NODE_NAME); a configuration error stops
// the process with a message naming the parameter and exit status 1.
#include <ros/ros.h>

#include "fsw_nodes.h"
#include "mission_monitor.h"
#include "mission_recorder.h"
#include "sensor_nodes.h"
#include "truth_dynamics_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, ADCS_NODE_NAME);
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<adcs::nodes::ADCS_NODE_CLASS> node;
  if (!adcs::nodes::reportStartupError(ADCS_NODE_NAME, [&] {
        node = std::make_unique<adcs::nodes::ADCS_NODE_CLASS>(nh, pnh);
      })) {
    return 1;
  }
  ros::spin();
  return 0;
}
