// mission_recorder: writes the graph's topics into one LZ4-compressed bag with nothing
// dropped. It takes part in the start-up handshake (the truth does not tick before it is
// subscribed) and subscribes with queues deep enough for the lockstep speed, unlike
// `rosbag record -a`, which discovers topics by polling and drops under load. The bag starts
// with a latched adcs/metadata message (MissionMetadata) describing the run.
//
// ~profile (full, default, minimal) chooses what goes in: bridge/record_plan.cpp, README
// "Bags".
#include <cubesat_adcs/MissionMetadata.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <rosbag/bag.h>

#include <boost/function.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/bridge/record_plan.h"
#include "node_base.h"

#ifndef ADCS_SOFTWARE_VERSION
#define ADCS_SOFTWARE_VERSION "unknown"
#endif

namespace adcs::nodes {

class MissionRecorderNode : public NodeBase {
 public:
  MissionRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kMissionRecorder, NodeSide::kGround) {
    const std::string path = param<std::string>("bag", "", [](const std::string& p) {
      if (p.empty()) throw std::invalid_argument("missing (the bag file to write)");
      return p;
    });
    const std::string actuators =
        param<std::string>("actuators", "wheels_and_jets", [](const std::string& a) {
          parseActuatorConfig(a);  // the same set the mode manager accepts
          return a;
        });
    const RecordProfile profile = param<std::string>("profile", "default", parseRecordProfile);
    start_ = clock().stamp(0);
    bag_.open(path, rosbag::bagmode::Write);
    bag_.setCompression(rosbag::compression::LZ4);
    writeMetadata(actuators);
    for (const RecordedTopic& t : recordPlan(profile)) {
      ros::Subscriber& s = subscribe(t.name, t.rate);
      if (t.waited) watchConnection(&s);
    }
    ROS_INFO("mission_recorder: writing %s", path.c_str());
  }

  ~MissionRecorderNode() override {
    bag_.close();
    std::string counts;
    for (const auto& [topic, n] : counts_) counts += " " + topic + ":" + std::to_string(n);
    std::printf("mission_recorder: closed the bag;%s\n", counts.c_str());
  }

 private:
  ros::Subscriber& subscribe(const std::string& name, RecordRate rate) {
    const std::string topic = ros::names::resolve(name);  // bags hold full names
    boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)> cb =
        [this, topic, rate](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
          if (keep(*e.getConstMessage(), rate)) onMessage(e, topic);
        };
    subs_.push_back(std::make_unique<ros::Subscriber>(nh_.subscribe<topic_tools::ShapeShifter>(
        topic, 100000, cb, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay())));
    return *subs_.back();
  }

  void writeMetadata(const std::string& actuators) {
    const auto m = metadataMsg(plant(), params(), actuators, ADCS_SOFTWARE_VERSION, start_);
    const std::string topic = ros::names::resolve(names::kMetadata);
    bag_.write(topic, start_, m, latchedHeader<cubesat_adcs::MissionMetadata>(topic));
  }

  bool keep(const topic_tools::ShapeShifter& m, RecordRate rate) {
    if (rate == RecordRate::kEvery) return true;
    if (rate == RecordRate::kOneHertz) {
      try {
        return onWholeSecond(clock().tickOf(headerStamp(m)), clock().dt_s());
      } catch (const std::invalid_argument&) {
        return true;  // not on the grid: keep it, the analysis will say so
      }
    }
    // kOnChange (diagnostics): a status when its level or message changed, else once a
    // minute of sim time.
    const auto array = m.instantiate<diagnostic_msgs::DiagnosticArray>();
    const std::lock_guard<std::mutex> lock(mutex());
    bool changed = false;
    for (const auto& st : array->status) {
      changed |= status_filter_.keep(st.name, st.level, st.message, array->header.stamp.toSec());
    }
    return changed;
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
  StatusChangeFilter status_filter_;
  ros::Time start_;
  std::vector<std::unique_ptr<ros::Subscriber>> subs_;
  std::map<std::string, long> counts_;
};

}  // namespace adcs::nodes

ADCS_NODE(MissionRecorderNode, names::kMissionRecorder)
