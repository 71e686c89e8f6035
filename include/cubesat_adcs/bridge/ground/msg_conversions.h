// What the ground-support nodes (mission_monitor, mission_recorder) need beyond both sides'
// conversions: the bag's metadata and the serialized messages they write.
#pragma once

#include <cubesat_adcs/MissionMetadata.h>
#include <ros/this_node.h>
#include <topic_tools/shape_shifter.h>

#include <string>

#include "cubesat_adcs/bridge/fsw/msg_conversions.h"
#include "cubesat_adcs/bridge/plant/msg_conversions.h"
#include "cubesat_adcs/core/common/map_param_source.h"

namespace adcs::bridge {

/// What a bag says about its run: the software version, the plant's mission constants and
/// both sides' configuration as YAML (from `params`, the node's whole parameter view).
cubesat_adcs::MissionMetadata metadataMsg(const PlantConfig& plant, const MapParamSource& params,
                                          const std::string& actuators,
                                          const std::string& software_version,
                                          const ros::Time& stamp);
/// The connection header of a latched topic carrying M, for a message written into a bag
/// (rosbag play then republishes it latched).
template <class M>
boost::shared_ptr<ros::M_string> latchedHeader(const std::string& topic) {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["latching"] = "1";
  (*h)["callerid"] = ros::this_node::getName();
  (*h)["topic"] = topic;
  (*h)["type"] = ros::message_traits::datatype<M>();
  (*h)["md5sum"] = ros::message_traits::md5sum<M>();
  (*h)["message_definition"] = ros::message_traits::definition<M>();
  return h;
}
/// header.stamp of a serialized message whose first field is a std_msgs/Header (seq,
/// stamp.secs, stamp.nsecs, ...); ros::Time() when it is too short to have one.
ros::Time headerStamp(const topic_tools::ShapeShifter& m);

}  // namespace adcs::bridge
