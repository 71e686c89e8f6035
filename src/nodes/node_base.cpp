#include "node_base.h"

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/nodes/ros_param_source.h"

namespace adcs::nodes {

double wallNow_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void reportStartupFailure(const std::string& node, const std::string& reason) {
  ROS_FATAL("%s: cannot start: %s", node.c_str(), reason.c_str());
  if (ros::isInitialized() && ros::master::check()) {
    ros::param::set(std::string("/adcs/failures/") + node, reason);
  }
}

void InputHealth::report(diagnostic_updater::DiagnosticStatusWrapper& stat) const {
  if (stale) {
    std::ostringstream os;
    os.precision(1);
    os << std::fixed << "inputs stale: nothing received for " << stale_for_s << " s (wall clock)";
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, os.str());
  } else if (rejected != 0 || untrusted != 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 untrusted != 0 ? "ignored messages from untrusted publishers"
                                : "rejected malformed input messages");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "inputs ok");
  }
  stat.add("accepted messages", accepted);
  stat.add("rejected messages", rejected);
  stat.add("untrusted messages", untrusted);
  stat.add("last rejection", last_error.empty() ? "none" : last_error);
  stat.add("last untrusted publisher", last_untrusted.empty() ? "none" : last_untrusted);
  stat.add("stale", stale);
}

namespace {

std::vector<std::string> namespacesOf(NodeSide side) {
  std::vector<std::string> ns;
  auto add = [&](const auto& list) {
    for (const char* n : list) {
      if (std::find(ns.begin(), ns.end(), n) == ns.end()) ns.emplace_back(n);
    }
  };
  if (side != NodeSide::kOnboard) add(names::kPlantNamespaces);
  if (side != NodeSide::kPlant) add(names::kOnboardNamespaces);
  return ns;
}

/// Which node publishes each input topic of the graph.
const std::map<std::string, const char*>& publisherOfTopic() {
  static const std::map<std::string, const char*> m = {
      {names::kTruthState, names::kTruthDynamics},
      {names::kWheels, names::kTruthDynamics},
      {names::kAppliedCommand, names::kTruthDynamics},
      {names::kGyroTopic, names::kGyro},
      {names::kStarTrackerTopic, names::kStarTracker},
      {names::kAttitude, names::kEstimator},
      {names::kTorqueCommand, names::kModeManager},
      {names::kActuatorCommand, names::kAllocator}};
  return m;
}

}  // namespace

MapParamSource loadRosParams(const ros::NodeHandle& nh, NodeSide side) {
  std::string dir;
  if (!nh.getParam(names::kConfigDirParam, dir)) {
    throw ConfigError(std::string(names::kConfigDirParam) +
                      ": missing (the directory of config/*.yaml; launch/config.launch sets it)");
  }
  std::vector<std::string> optional;
  if (side != NodeSide::kOnboard) optional.emplace_back(configSideName(ConfigSide::kPlant));
  if (side != NodeSide::kPlant) optional.emplace_back(configSideName(ConfigSide::kOnboard));
  return RosParamSource(nh, namespacesOf(side), dir, optional);
}

ReadyAnnouncer::ReadyAnnouncer(ros::NodeHandle& nh, std::string name,
                               std::vector<ros::Subscriber*> inputs)
    : name_(std::move(name)), inputs_(std::move(inputs)) {
  pub_ = nh.advertise<std_msgs::String>(names::kReady, 1, true);
  timer_ = nh.createWallTimer(ros::WallDuration(0.05), &ReadyAnnouncer::check, this);
}

void ReadyAnnouncer::check(const ros::WallTimerEvent&) {
  for (const ros::Subscriber* s : inputs_) {
    if (s->getNumPublishers() == 0) return;
  }
  std_msgs::String m;
  m.data = name_;
  pub_.publish(m);
  timer_.stop();
}

NodeBase::NodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name, NodeSide side)
    // Statuses are named "<node>: <task>" even when several nodes share a process.
    : nh_(nh), pnh_(pnh), name_(std::move(name)), diagnostics_(nh, pnh, "/" + name_) {
  params_ = loadRosParams(nh_, side);
  if (side != NodeSide::kOnboard) plant_ = loadPlantConfig(params_);
  if (side != NodeSide::kPlant) onboard_ = loadOnboardConfig(params_);
  const std::string epoch = plant_ ? plant_->mission.epoch_utc : onboard_->epoch_utc;
  const double dt = plant_ ? plant_->mission.control_period_s : onboard_->control_period_s;
  clock_.emplace(MissionClock::fromIso8601(epoch).epochUnixSeconds(), dt);

  nh_.param<std::string>(names::kTrustedPublisherParam, trusted_override_, "");
  nh_.param<std::string>(names::kManagerParam, manager_, "");
  pnh_.param("stale_after_s", stale_after_s_, stale_after_s_);
  if (!(std::isfinite(stale_after_s_) && stale_after_s_ > 0.0)) {
    throw ConfigError(pnh_.resolveName("stale_after_s") +
                      ": must be a positive number of wall seconds");
  }
  diagnostics_.setHardwareID("cubesat_adcs/" + name_);
  diagnostics_.add("inputs",
                   [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  stale_timer_ = nh_.createWallTimer(ros::WallDuration(std::min(1.0, stale_after_s_ / 2.0)),
                                     &NodeBase::checkStale, this);
}

std::string NodeBase::trustedPublisher(const std::string& topic) const {
  if (trusted_override_ == "*") return "";  // any publisher
  if (!trusted_override_.empty()) return ros::names::resolve(trusted_override_);
  if (!manager_.empty()) return ros::names::resolve(manager_);
  const auto it = publisherOfTopic().find(topic);
  if (it == publisherOfTopic().end()) return "";
  return ros::names::resolve(it->second);
}

void NodeBase::reject(const std::string& what, const std::exception& e) {
  ++health_.rejected;
  health_.last_error = what + ": " + e.what();
  ROS_WARN_THROTTLE(5.0, "%s: rejected %s (%ld so far)", name_.c_str(), health_.last_error.c_str(),
                    health_.rejected);
}

void NodeBase::untrusted(const std::string& topic, const std::string& publisher) {
  ++health_.untrusted;
  health_.last_untrusted = publisher + " on " + topic;
  ROS_WARN_THROTTLE(5.0, "%s: ignored %s from %s, not the configured publisher (%ld so far)",
                    name_.c_str(), topic.c_str(), publisher.c_str(), health_.untrusted);
}

void NodeBase::announceWhenConnected() {
  ready_ = std::make_unique<ReadyAnnouncer>(nh_, name_, inputs_);
}

void NodeBase::checkStale(const ros::WallTimerEvent&) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (health_.last_input_wall_s <= 0.0) return;  // not started yet: the handshake waits
  const double quiet = wallNow_s() - health_.last_input_wall_s;
  const bool was_stale = health_.stale;
  health_.stale = quiet > stale_after_s_;
  health_.stale_for_s = quiet;
  if (health_.stale) {
    if (!was_stale)
      ROS_ERROR("%s: inputs stale: nothing received for %.1f s", name_.c_str(), quiet);
    // Sim time stops with the truth, so the sim-time diagnostics would fall silent.
    diagnostics_.force_update();
  } else if (was_stale) {
    ROS_INFO("%s: inputs back after %.1f s", name_.c_str(), quiet);
  }
}

}  // namespace adcs::nodes
