// Standalone FloorHop / FloorDriver (floor_nodelets.cpp), one process each, spinning one
// thread as the graph's standalone nodes do. The class is chosen at compile time
// (FLOOR_NAME, FLOOR_FACTORY from test/bench/floor.cmake); exit status 1 when it fails.
// ~local_hops:=true (floor.launch mode:=one_thread): hops 1 .. hops-1 run in this process too,
// on the same single spinner thread and without a nodelet manager.
#include <ros/ros.h>

#include <memory>
#include <string>
#include <vector>

#include "floor.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, FLOOR_NAME);
  ros::NodeHandle nh, pnh("~");
  std::vector<std::unique_ptr<adcs::floor::FloorNode>> nodes;
  try {
    if (pnh.param("local_hops", false)) {
      int hops = 5;
      std::string key;
      if (pnh.searchParam("hops", key)) pnh.getParam(key, hops);
      for (int k = 1; k < hops; ++k) {
        const std::string hop = "hop" + std::to_string(k);
        pnh.setParam(hop + "/stage", k);
        nodes.push_back(adcs::floor::makeFloorHop(
            nh, ros::NodeHandle(pnh, hop,
                                {{"in", nh.resolveName("m" + std::to_string(k - 1))},
                                 {"out", nh.resolveName("m" + std::to_string(k))}})));
      }
    }
    nodes.push_back(adcs::floor::FLOOR_FACTORY(nh, pnh));
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", FLOOR_NAME, e.what());
    return 1;
  }
  ros::spin();
  return nodes.back()->exitCode();
}
