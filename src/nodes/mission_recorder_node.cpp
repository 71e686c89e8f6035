// mission_recorder: writes the graph's topics into one LZ4-compressed bag with nothing lost
// and nothing foreign. It takes part in the lockstep: it publishes how far the bag holds the
// truth's ticks (adcs/recorder_status, RecordLedger) and the truth runs at most
// mission/record_window_ticks ahead of it, so no queue between the graph and the bag can
// overflow however slow the disk. A message from a publisher other than the topic's own
// (names.h) is refused and counted, never recorded. A write error, or a file system about to
// fill up (~min_free_mb), stops the recording: the bag is closed (indexed) at once and the
// status says FAILED with the reason, on which the truth aborts the mission. The bag starts
// with a latched adcs/metadata message (MissionMetadata) and ends with the final
// adcs/recorder_status: what it holds, per topic.
//
// ~profile (full, default, minimal) chooses what goes in: bridge/record_plan.cpp, README
// "Bags".
#include <cubesat_adcs/MissionMetadata.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <rosbag/bag.h>
#include <sys/statvfs.h>

#include <boost/function.hpp>
#include <cmath>
#include <filesystem>
#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/bridge/record_plan.h"
#include "node_base.h"

#ifndef ADCS_SOFTWARE_VERSION
#define ADCS_SOFTWARE_VERSION "unknown"
#endif

namespace adcs::nodes {

namespace {
/// Bytes available to an unprivileged writer on the file system holding `path`.
double freeBytes(const std::string& path) {
  struct statvfs s {};
  if (statvfs(path.c_str(), &s) != 0) return INFINITY;  // unknown: the write itself will tell
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}
}  // namespace

class MissionRecorderNode : public NodeBase {
 public:
  MissionRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kMissionRecorder, NodeSide::kGround),
        ledger_(ros::names::resolve(names::kTruthState),
                ros::names::resolve(names::kAppliedCommand), plant().ticks(),
                plant().mission.record_window_ticks / 4) {
    path_ = param<std::string>("bag", "", [](const std::string& p) {
      if (p.empty()) throw std::invalid_argument("missing (the bag file to write)");
      return std::filesystem::absolute(p).string();
    });
    const std::string actuators =
        param<std::string>("actuators", "wheels_and_jets", [](const std::string& a) {
          parseActuatorConfig(a);  // the same set the mode manager accepts
          return a;
        });
    const RecordProfile profile = param<std::string>("profile", "default", parseRecordProfile);
    min_free_bytes_ = 1e6 * param("min_free_mb", 8.0, [](double mb) {
      if (!(std::isfinite(mb) && mb >= 1.0)) throw std::invalid_argument("must be >= 1 [MB]");
      return mb;
    });
    start_ = clock().stamp(0);
    open(actuators);
    status_pub_ = nh_.advertise<cubesat_adcs::RecorderStatus>(names::kRecorderStatus, 10, true);
    for (const RecordedTopic& t : recordPlan(profile)) {
      ros::Subscriber& s = subscribe(t.name, t.rate);
      if (t.waited) watchConnection(&s);
    }
    addStatus("bag", [this] { return ledger_.report(); });
    publishProgress();
    ROS_INFO("mission_recorder: writing %s", path_.c_str());
  }

  ~MissionRecorderNode() override {
    const std::lock_guard<std::mutex> lock(mutex());
    ledger_.close();
    close();
    std::string counts;
    for (const auto& [topic, t] : ledger_.topics()) {
      counts += " " + topic + ":" + std::to_string(t.written);
    }
    std::printf("mission_recorder: closed the bag %s;%s\n", path_.c_str(), counts.c_str());
  }

 private:
  void open(const std::string& actuators) {
    const double free = freeBytes(std::filesystem::path(path_).parent_path().string());
    if (free < min_free_bytes_) throw std::runtime_error(lowSpace(free));
    try {
      bag_.open(path_, rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
      throw std::runtime_error("cannot write the bag " + path_ + ": " + e.what());
    }
    bag_.setCompression(rosbag::compression::LZ4);
    const auto m = metadataMsg(plant(), params(), actuators, ADCS_SOFTWARE_VERSION, start_);
    const std::string topic = ros::names::resolve(names::kMetadata);
    bag_.write(topic, start_, m, latchedHeader<cubesat_adcs::MissionMetadata>(topic));
  }

  std::string lowSpace(double free) const {
    char text[160];
    std::snprintf(text, sizeof(text), "%.1f MB free, below ~min_free_mb (%.1f MB)", free / 1e6,
                  min_free_bytes_ / 1e6);
    return "cannot write the bag " + path_ + ": its file system is full (" + text + ")";
  }

  ros::Subscriber& subscribe(const std::string& name, RecordRate rate) {
    const std::string topic = ros::names::resolve(name);  // bags hold full names
    const bool per_tick = isPerTick(name);
    boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)> cb =
        [this, topic, rate, per_tick, trusted = trustedPublisher(name)](
            const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
          onMessage(e, topic, rate, per_tick, trusted);
        };
    subs_.push_back(std::make_unique<ros::Subscriber>(nh_.subscribe<topic_tools::ShapeShifter>(
        topic, 100000, cb, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay())));
    return *subs_.back();
  }

  /// The header-stamped topics published once per tick (names.h, and the disturbances).
  static bool isPerTick(const std::string& name) {
    if (name == names::kDisturbances) return true;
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
    const topic_tools::ShapeShifter& m = *event.getConstMessage();
    long k = -1;
    if (per_tick) {
      try {
        k = clock().tickOf(headerStamp(m));
      } catch (const std::invalid_argument& e) {
        reject(topic, e);  // off the grid: recorded as it came, the analysis will say so
      }
    }
    const bool written = recording() && keep(m, rate, k) && write(event, topic);
    ledger_.arrived(topic, k, written);
    if (!recording()) close();
    if (ledger_.progressDue()) publishProgress();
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

  /// False when the write failed (the ledger then says why).
  bool write(const ros::MessageEvent<topic_tools::ShapeShifter const>& event,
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
    } catch (const rosbag::BagException& e) {
      ledger_.fail("cannot write the bag " + path_ + ": " + e.what());
      return false;
    }
    // The file system is checked every 256 kB written: a chunk (768 kB before compression)
    // and the index must still fit when the recording stops.
    unchecked_bytes_ += event.getConstMessage()->size();
    if (unchecked_bytes_ >= 256 * 1024) {
      unchecked_bytes_ = 0;
      const double free = freeBytes(std::filesystem::path(path_).parent_path().string());
      if (free < min_free_bytes_) ledger_.fail(lowSpace(free));
    }
    return true;
  }

  void publishProgress() {
    status_pub_.publish(toMsg(ledger_, plant().ticks(), path_, clock()));
  }

  /// Ends the bag (once): the final status goes in, then the index.
  void close() {
    if (!bag_.isOpen()) return;
    const ros::Time t = std::max(ros::Time::now(), start_);
    try {
      bag_.write(ros::names::resolve(names::kRecorderStatus), t,
                 toMsg(ledger_, plant().ticks(), path_, clock()));
      bag_.close();
    } catch (const rosbag::BagException& e) {
      ledger_.fail("cannot close the bag " + path_ + " (rosbag reindex may recover it): " +
                   e.what());
    }
    if (ledger_.progress().state == RecordState::kFailed) {
      ROS_ERROR("mission_recorder: %s", ledger_.progress().reason.c_str());
      publishProgress();
    }
  }

  rosbag::Bag bag_;
  std::string path_;
  RecordLedger ledger_;
  double min_free_bytes_ = 0.0;
  long unchecked_bytes_ = 0;
  StatusChangeFilter status_filter_;
  ros::Time start_;
  ros::Publisher status_pub_;
  std::vector<std::unique_ptr<ros::Subscriber>> subs_;
};

}  // namespace adcs::nodes

ADCS_NODE(MissionRecorderNode, names::kMissionRecorder)
