// mission_recorder: writes the graph's topics into one LZ4-compressed bag with nothing lost
// and nothing foreign. It takes part in the lockstep: it publishes how far the bag holds the
// truth's ticks (adcs/recorder_status, RecordLedger) and the truth runs at most
// mission/record_window_ticks ahead of it, so no queue between the graph and the bag can
// overflow however slow the disk. A message from a publisher other than the topic's own
// (names.h) is refused and counted, never recorded. A write error, or a file system about to
// fill up (~min_free_mb; MissionBag), stops the recording: the bag is closed (indexed) at once
// and the status says FAILED with the reason, on which the truth aborts the mission. The bag
// starts with a latched adcs/metadata message (MissionMetadata) and ends with the final
// adcs/recorder_status: what it holds, per topic.
//
// ~profile (full, default, minimal) chooses what goes in: bridge/record_plan.cpp, README
// "Bags".
#include <cubesat_adcs/MissionMetadata.h>
#include <diagnostic_msgs/DiagnosticArray.h>

#include <boost/function.hpp>
#include <cmath>
#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/bridge/mission_bag.h"
#include "cubesat_adcs/bridge/record_plan.h"
#include "ground_node_base.h"

#ifndef ADCS_SOFTWARE_VERSION
#define ADCS_SOFTWARE_VERSION "unknown"
#endif

namespace adcs::nodes {

class MissionRecorderNode : public GroundNodeBase {
 public:
  MissionRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : GroundNodeBase(nh, pnh, names::node::kMissionRecorder),
        ledger_(ros::names::resolve(names::topic::kTruthState),
                ros::names::resolve(names::topic::kAppliedCommand), plant().ticks(),
                plant().mission.record_window_ticks / 4),
        bag_(param<std::string>("bag", "", nonEmpty), 1e6 * param("min_free_mb", 8.0, atLeast1),
             pnh_.resolveName("min_free_mb")),
        start_(clock().stamp(0)) {
    const std::string actuators =
        param<std::string>("actuators", "wheels_and_jets", [](const std::string& a) {
          parseActuatorConfig(a);  // the same set the mode manager accepts
          return a;
        });
    const RecordProfile profile = param<std::string>("profile", "default", parseRecordProfile);
    const std::string metadata = ros::names::resolve(names::topic::kMetadata);
    bag_.write(metadata, start_,
               metadataMsg(plant(), params(), actuators, ADCS_SOFTWARE_VERSION, start_),
               latchedHeader<cubesat_adcs::MissionMetadata>(metadata));
    status_pub_ =
        nh_.advertise<cubesat_adcs::RecorderStatus>(names::topic::kRecorderStatus, 10, true);
    for (const RecordedTopic& t : recordPlan(profile)) {
      ros::Subscriber& s = subscribe(t.name, t.rate);
      if (t.waited) watchConnection(&s);
    }
    addStatus("bag", [this] { return ledger_.report(); });
    publishProgress();
    ROS_INFO("mission_recorder: writing %s", bag_.path().c_str());
  }

  ~MissionRecorderNode() override {
    const std::lock_guard<std::mutex> lock(mutex());
    ledger_.close();
    close();
    std::string counts;
    for (const auto& [topic, t] : ledger_.topics()) {
      counts += " " + topic + ":" + std::to_string(t.written);
    }
    std::printf("mission_recorder: closed the bag %s;%s\n", bag_.path().c_str(), counts.c_str());
  }

 private:
  static std::string nonEmpty(const std::string& p) {
    if (p.empty()) throw std::invalid_argument("missing (the bag file to write)");
    return p;
  }
  static double atLeast1(double mb) {
    if (!(std::isfinite(mb) && mb >= 1.0)) throw std::invalid_argument("must be >= 1 [MB]");
    return mb;
  }

  ros::Subscriber& subscribe(const std::string& name, RecordRate rate) {
    const std::string topic = ros::names::resolve(name);  // bags hold full names
    boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)> cb =
        [this, topic, rate, per_tick = isPerTick(name), trusted = trustedPublisher(name)](
            const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
          onMessage(e, topic, rate, per_tick, trusted);
        };
    subs_.push_back(std::make_unique<ros::Subscriber>(nh_.subscribe<topic_tools::ShapeShifter>(
        topic, 100000, cb, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay())));
    return *subs_.back();
  }

  /// The header-stamped topics published once per tick (names.h kTopicPublishers).
  static bool isPerTick(const std::string& name) {
    for (const auto& [topic, node] : names::kTopicPublishers) {
      if (name == topic) return true;
    }
    return false;
  }

  void onMessage(const ros::MessageEvent<topic_tools::ShapeShifter const>& event,
                 const std::string& topic, RecordRate rate, bool per_tick,
                 const std::string& trusted) {
    const std::lock_guard<std::mutex> lock(mutex());
    if (!trusted.empty() && event.getPublisherName() != trusted) {
      ledger_.refused(topic);
      return untrusted(topic, event.getPublisherName());
    }
    long k = -1;
    if (per_tick) {
      try {
        k = clock().tickOf(headerStamp(*event.getConstMessage()));
      } catch (const std::invalid_argument& e) {
        reject(topic, e);  // off the grid: recorded as it came, the analysis will say so
      }
    }
    // Bag time is the receipt time on the sim clock; before the first /clock it is zero, so
    // those (latched, start-up) messages get the mission epoch, the time of tick 0.
    const bool written = recording() && keep(*event.getConstMessage(), rate, k) &&
                         bag_.write(topic, event, std::max(event.getReceiptTime(), start_));
    if (!bag_.failure().empty()) ledger_.fail(bag_.failure());
    ledger_.arrived(topic, k, written);
    if (!recording()) close();
    if (ledger_.progressDue()) publishProgress();
    diagnostics_.update();  // its bag and inputs statuses, at the diagnostics' own rate
  }

  bool recording() const { return ledger_.progress().state == RecordState::kRecording; }

  bool keep(const topic_tools::ShapeShifter& m, RecordRate rate, long k) {
    if (rate == RecordRate::kEvery) return true;
    if (rate == RecordRate::kOneHertz) return k < 0 || onWholeSecond(k, clock().dt_s());
    // kOnChange (diagnostics): a status when its level or message changed, else once a
    // minute of sim time.
    const auto array = m.instantiate<diagnostic_msgs::DiagnosticArray>();
    bool changed = false;
    for (const auto& st : array->status) {
      changed |= status_filter_.keep(st.name, st.level, st.message, array->header.stamp.toSec());
    }
    return changed;
  }

  void publishProgress() {
    status_pub_.publish(toMsg(ledger_, plant().ticks(), bag_.path(), clock()));
  }

  /// Ends the bag (once): the final status goes in, then the index.
  void close() {
    if (!bag_.isOpen()) return;
    bag_.close(ros::names::resolve(names::topic::kRecorderStatus),
               std::max(ros::Time::now(), start_),
               toMsg(ledger_, plant().ticks(), bag_.path(), clock()));
    if (!bag_.failure().empty()) ledger_.fail(bag_.failure());
    if (ledger_.progress().state == RecordState::kFailed) {
      ROS_ERROR("mission_recorder: %s", ledger_.progress().reason.c_str());
      publishProgress();
    }
  }

  RecordLedger ledger_;
  MissionBag bag_;
  ros::Time start_;
  StatusChangeFilter status_filter_;
  ros::Publisher status_pub_;
  std::vector<std::unique_ptr<ros::Subscriber>> subs_;
};

}  // namespace adcs::nodes

ADCS_NODE(MissionRecorderNode, names::node::kMissionRecorder)
