#include "node_base.h"

#include <std_msgs/String.h>

#include <cmath>
#include <map>

#include "cubesat_adcs/core/common/epoch.h"

namespace adcs::nodes {

double wallNow_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::map<std::string, NodeFactory>& nodeFactories() {
  static std::map<std::string, NodeFactory> factories;
  return factories;
}

void reportStartupFailure(const std::string& node, const std::string& reason) {
  ROS_FATAL("%s: cannot start: %s", node.c_str(), reason.c_str());
  if (ros::isInitialized() && ros::master::check()) {
    ros::param::set(std::string(names::param::kFailures) + "/" + node, reason);
    // Under the process's name too when it hosts several nodes (adcs_graph), as adcs_launch
    // looks the reason up by the process that died.
    const std::string& name = ros::this_node::getName();
    const std::string process = name.substr(name.rfind('/') + 1);
    if (!process.empty() && process != node) {
      ros::param::set(std::string(names::param::kFailures) + "/" + process, node + ": " + reason);
    }
  }
}

NodeBase::NodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name, MapParamSource params,
                   const SharedConfig& shared)
    // Statuses are named "<node>: <task>" even when several nodes share a process.
    : nh_(nh),
      pnh_(pnh),
      name_(std::move(name)),
      params_(std::move(params)),
      clock_(MissionClock::fromIso8601(shared.epoch_utc).epochUnixSeconds(),
             shared.control_period_s),
      units_(unitCounts(shared.jets, shared.wheels)),
      diagnostics_queue_(nh_.advertise<diagnostic_msgs::DiagnosticArray>(names::topic::kDiagnostics,
                                                                         names::kTickQueue)),
      diagnostics_(nh, pnh, "/" + name_) {
  nh_.param<std::string>(names::param::kTrustedPublisher, trusted_override_, "");
  nh_.param<std::string>(names::param::kManager, manager_, "");
  stale_after_s_ = param("stale_after_s", 3.0, [](double s) {
    if (!(std::isfinite(s) && s > 0.0)) throw std::invalid_argument("must be positive [wall s]");
    return s;
  });
  diagnostics_.setHardwareID("cubesat_adcs/" + name_);
  addStatus("inputs", [this] { return health_.report(); });
  stale_timer_ = nh_.createWallTimer(ros::WallDuration(std::min(1.0, stale_after_s_ / 2.0)),
                                     &NodeBase::checkStale, this);
}

std::string NodeBase::trustedPublisher(const std::string& topic) const {
  if (trusted_override_ == "*") return "";  // any publisher
  const char* publisher = nullptr;
  for (const auto& [t, node] : names::kTopicPublishers) {
    if (t == topic) publisher = node;
  }
  for (const auto& [t, node] : names::kEventTopicPublishers) {
    if (t == topic) publisher = node;
  }
  if (publisher == nullptr) return "";  // a topic of several publishers (/tf, /diagnostics)
  if (!trusted_override_.empty()) return ros::names::resolve(trusted_override_);
  if (!manager_.empty()) return ros::names::resolve(manager_);
  return ros::names::resolve(publisher);
}

void publishTf(const ros::Publisher& pub, std::vector<geometry_msgs::TransformStamped> transforms) {
  tf2_msgs::TFMessage m;
  m.transforms = std::move(transforms);
  publishShared(pub, std::move(m));
}

void NodeBase::reject(const std::string& what, const std::exception& e) {
  // Counted before the log macro: ROS_WARN_THROTTLE evaluates its arguments only when it logs.
  const std::string& why = health_.countRejected(what, e.what());
  ROS_WARN_THROTTLE(5.0, "%s: rejected %s (%ld so far)", name_.c_str(), why.c_str(),
                    health_.rejected);
}

void NodeBase::untrusted(const std::string& topic, const std::string& publisher) {
  health_.countUntrusted(topic, publisher);
  ROS_WARN_THROTTLE(5.0, "%s: ignored %s from %s, not the configured publisher (%ld so far)",
                    name_.c_str(), topic.c_str(), publisher.c_str(), health_.untrusted);
}

void NodeBase::addStatus(const std::string& task, std::function<StatusReport()> report) {
  diagnostics_.add(task,
                   [report = std::move(report)](diagnostic_updater::DiagnosticStatusWrapper& s) {
                     toMsg(report(), s);
                   });
}

void NodeBase::endGraphAfter(double wall_s) {
  end_timer_ = nh_.createWallTimer(
      ros::WallDuration(wall_s), [](const ros::WallTimerEvent&) { ros::shutdown(); }, true);
}

ReadyAnnouncer::ReadyAnnouncer(ros::NodeHandle& nh, std::string name,
                               std::vector<ros::Subscriber*> inputs)
    : name_(std::move(name)), inputs_(std::move(inputs)) {
  pub_ = nh.advertise<std_msgs::String>(names::topic::kReady, 1, true);
  timer_ = nh.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
    if (!connected(inputs_)) return;
    std_msgs::String m;
    m.data = name_;
    pub_.publish(m);
    timer_.stop();
  });
}

bool ReadyAnnouncer::connected(const std::vector<ros::Subscriber*>& inputs) {
  for (const ros::Subscriber* s : inputs) {
    if (s->getNumPublishers() == 0) return false;
  }
  return true;
}

void NodeBase::announceWhenConnected() {
  ready_ = std::make_unique<ReadyAnnouncer>(nh_, name_, inputs_);
}

void NodeBase::checkStale(const ros::WallTimerEvent&) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const InputHealth::Watch w = health_.watch(wallNow_s(), stale_after_s_);
  if (w == InputHealth::Watch::kBecameStale)
    ROS_ERROR("%s: inputs stale: nothing received for %.1f s", name_.c_str(), health_.stale_for_s);
  if (w == InputHealth::Watch::kBack)
    ROS_INFO("%s: inputs back after %.1f s", name_.c_str(), health_.stale_for_s);
  // Sim time stops with the truth, so the sim-time diagnostics would fall silent.
  if (health_.stale) diagnostics_.force_update();
}

}  // namespace adcs::nodes
