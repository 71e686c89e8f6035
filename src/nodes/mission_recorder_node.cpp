// mission_recorder: writes the graph's topics into one bag with nothing dropped. It takes
// part in the start-up handshake (the truth does not tick before it is subscribed) and
// subscribes with queues deep enough for the lockstep speed, unlike `rosbag record -a`,
// which discovers topics by polling and drops under load. The bag starts with a latched
// adcs/metadata message (MissionMetadata) describing the run.
#include <cubesat_adcs/MissionMetadata.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <boost/function.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "node_base.h"

#ifndef ADCS_SOFTWARE_VERSION
#define ADCS_SOFTWARE_VERSION "unknown"
#endif

namespace adcs::nodes {

namespace {
// Topics whose publisher exists before the first tick (the handshake waits for them). The
// others (diagnostics, rosout) are recorded too but not waited for.
const std::vector<std::string> kGraphTopics = {
    names::kClock,          names::kTruthState, names::kDisturbances,     names::kAppliedCommand,
    names::kMissionStatus,  names::kGyroTopic,  names::kStarTrackerTopic, names::kWheels,
    names::kAttitude,       names::kTorqueCommand, names::kMode,          names::kActuatorCommand,
    "/tf",                  "/tf_static"};
const std::vector<std::string> kExtraTopics = {"/diagnostics", "/rosout_agg"};
}  // namespace

class MissionRecorderNode : public NodeBase {
 public:
  MissionRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kMissionRecorder, NodeSide::kGround) {
    std::string path;
    if (!pnh_.getParam("bag", path) || path.empty()) {
      throw ConfigError(pnh_.resolveName("bag") + ": missing (the bag file to write)");
    }
    std::string actuators = "wheels_and_jets";
    pnh_.param<std::string>("actuators", actuators, actuators);
    start_ = clock().stamp(0);
    bag_.open(path, rosbag::bagmode::Write);
    writeMetadata(actuators);
    for (const auto& t : kGraphTopics) watchConnection(&subscribe(t));
    for (const auto& t : kExtraTopics) subscribe(t);
    announceWhenConnected();
    ROS_INFO("mission_recorder: writing %s", path.c_str());
  }

  ~MissionRecorderNode() override {
    bag_.close();
    std::string counts;
    for (const auto& [topic, n] : counts_) counts += " " + topic + ":" + std::to_string(n);
    std::printf("mission_recorder: closed the bag;%s\n", counts.c_str());
  }

 private:
  ros::Subscriber& subscribe(const std::string& name) {
    const std::string topic = ros::names::resolve(name);  // bags hold full names
    boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)> cb =
        [this, topic](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
          onMessage(e, topic);
        };
    subs_.push_back(std::make_unique<ros::Subscriber>(nh_.subscribe<topic_tools::ShapeShifter>(
        topic, 100000, cb, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay())));
    return *subs_.back();
  }

  void writeMetadata(const std::string& actuators) {
    cubesat_adcs::MissionMetadata m;
    m.header.stamp = start_;
    m.software_version = ADCS_SOFTWARE_VERSION;
    m.epoch_utc = plant().mission.epoch_utc;
    m.control_period = plant().mission.control_period_s;
    m.duration = plant().duration_s();
    m.orbit_period = plant().orbitPeriod_s();
    m.seed = plant().mission.seed;
    m.actuators = actuators;
    m.wheel_max_momentum = plant().wheels.max_momentum_Nms;
    m.jet_thrust = plant().jets.thrust_N;
    m.plant_config_yaml = toText(sideView(params(), ConfigSide::kPlant));
    m.onboard_config_yaml = toText(sideView(params(), ConfigSide::kOnboard));
    auto header = boost::make_shared<ros::M_string>();
    (*header)["latching"] = "1";
    (*header)["callerid"] = ros::this_node::getName();
    (*header)["topic"] = ros::names::resolve(names::kMetadata);
    (*header)["type"] = ros::message_traits::datatype<cubesat_adcs::MissionMetadata>();
    (*header)["md5sum"] = ros::message_traits::md5sum<cubesat_adcs::MissionMetadata>();
    (*header)["message_definition"] =
        ros::message_traits::definition<cubesat_adcs::MissionMetadata>();
    bag_.write(ros::names::resolve(names::kMetadata), start_, m, header);
  }

  void onMessage(const ros::MessageEvent<topic_tools::ShapeShifter const>& event,
                 const std::string& topic) {
    const std::lock_guard<std::mutex> lock(mutex());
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

  rosbag::Bag bag_;
  ros::Time start_;
  std::vector<std::unique_ptr<ros::Subscriber>> subs_;
  std::map<std::string, long> counts_;
};

}  // namespace adcs::nodes

ADCS_NODE(MissionRecorderNode)
