// mission_recorder: writes every topic of the graph into one bag with nothing dropped. It
// takes part in the start-up handshake (the truth does not tick before it is subscribed)
// and subscribes with queues deep enough for the lockstep speed, unlike `rosbag record -a`
// which discovers topics by polling and drops under load.
#pragma once

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cubesat_adcs/nodes/common.h"

namespace adcs::nodes {

class MissionRecorderNode {
 public:
  /// Parameters: ~bag (path), ~topics (list; default: every topic of the graph).
  MissionRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~MissionRecorderNode();

 private:
  void onMessage(const ros::MessageEvent<topic_tools::ShapeShifter const>& event,
                 const std::string& topic);

  rosbag::Bag bag_;
  ros::Time start_;  ///< the epoch (tick 0): bag time of messages received before /clock
  std::vector<ros::Subscriber> subs_;
  std::map<std::string, long> counts_;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

}  // namespace adcs::nodes
