#include "mission_recorder.h"

#include <boost/function.hpp>

namespace adcs::nodes {

namespace {
// Topics whose publisher exists before the first tick (the handshake waits for them). The
// others (diagnostics, rosout) are recorded too but not waited for.
const std::vector<std::string> kGraphTopics = {"/clock",
                                               "/sim/state",
                                               "/sim/disturbances",
                                               "/sim/applied_command",
                                               "/sensors/gyro",
                                               "/sensors/star_tracker",
                                               "/sensors/wheels",
                                               "/fsw/attitude",
                                               "/fsw/torque_command",
                                               "/fsw/mode",
                                               "/actuators/command",
                                               "/tf",
                                               "/tf_static"};
const std::vector<std::string> kExtraTopics = {"/diagnostics", "/rosout_agg"};
}  // namespace

MissionRecorderNode::MissionRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  std::string path;
  if (!pnh.getParam("bag", path) || path.empty()) {
    throw ConfigError(pnh.resolveName("bag") + ": missing (the bag file to write)");
  }
  start_ = makeTickClock(loadRosConfig(nh)).stamp(0);
  bag_.open(path, rosbag::bagmode::Write);
  std::vector<ros::Subscriber> waited;
  auto subscribe = [&](const std::string& topic) {
    boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)> cb =
        [this, topic](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
          onMessage(e, topic);
        };
    subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(topic, 100000, cb, ros::VoidConstPtr(),
                                                            ros::TransportHints().tcpNoDelay()));
    return subs_.back();
  };
  for (const auto& t : kGraphTopics) waited.push_back(subscribe(t));
  for (const auto& t : kExtraTopics) subscribe(t);
  ready_ = std::make_unique<ReadyAnnouncer>(nh, "mission_recorder", waited);
  ROS_INFO("mission_recorder: writing %s", path.c_str());
}

MissionRecorderNode::~MissionRecorderNode() {
  bag_.close();
  std::string counts;
  for (const auto& [topic, n] : counts_) counts += " " + topic + ":" + std::to_string(n);
  std::printf("mission_recorder: closed the bag;%s\n", counts.c_str());
}

void MissionRecorderNode::onMessage(const ros::MessageEvent<topic_tools::ShapeShifter const>& event,
                                    const std::string& topic) {
  // Bag time is the receipt time on the sim clock; before the first /clock it is zero, so
  // those (latched, start-up) messages get the mission epoch, the time of tick 0.
  const ros::Time t = std::max(event.getReceiptTime(), start_);
  try {
    const auto& header = event.getConnectionHeader();
    const auto latching = header.find("latching");
    if (latching != header.end() && latching->second == "1") {
      // Keep the connection header so a replay republishes /fsw/mode and /tf_static latched.
      bag_.write(topic, t, *event.getConstMessage(), boost::make_shared<ros::M_string>(header));
    } else {
      bag_.write(topic, t, *event.getConstMessage());
    }
    ++counts_[topic];
  } catch (const rosbag::BagException& e) {
    ROS_ERROR_THROTTLE(5.0, "mission_recorder: cannot write %s: %s", topic.c_str(), e.what());
  }
}

}  // namespace adcs::nodes
