#include "health.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace adcs::nodes {

double wallNow_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void InputHealth::reject(const std::string& node, const std::string& what,
                         const std::exception& e) {
  ++rejected;
  last_error = what + ": " + e.what();
  ROS_WARN_THROTTLE(5.0, "%s: rejected %s (%ld so far)", node.c_str(), last_error.c_str(),
                    rejected);
}

void InputHealth::report(diagnostic_updater::DiagnosticStatusWrapper& stat) const {
  if (stale) {
    std::ostringstream os;
    os.precision(1);
    os << std::fixed << "inputs stale: nothing received for " << stale_for_s << " s (wall clock)";
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, os.str());
  } else {
    stat.summary(rejected == 0 ? diagnostic_msgs::DiagnosticStatus::OK
                               : diagnostic_msgs::DiagnosticStatus::WARN,
                 rejected == 0 ? "inputs ok" : "rejected malformed input messages");
  }
  stat.add("accepted messages", accepted);
  stat.add("rejected messages", rejected);
  stat.add("last rejection", last_error.empty() ? "none" : last_error);
  stat.add("stale", stale);
}

TickGate::TickGate(const TickClock& clock, long max_lead_ticks)
    : clock_(clock), max_lead_(max_lead_ticks) {}

long TickGate::admit(const ros::Time& stamp) const {
  const long k = clock_.tickOf(stamp);
  if (k <= last_) {
    throw BadMessage("header.stamp: tick " + std::to_string(k) +
                     " is stale or repeated (last accepted " + std::to_string(last_) + ")");
  }
  if (last_ >= 0 && k > last_ + max_lead_) {
    throw BadMessage("header.stamp: tick " + std::to_string(k) +
                     " is in the future (last accepted " + std::to_string(last_) + ")");
  }
  return k;
}

InputWatchdog::InputWatchdog(ros::NodeHandle& nh, const ros::NodeHandle& pnh, InputHealth& health,
                             diagnostic_updater::Updater& diagnostics, std::string node)
    : health_(health), diagnostics_(diagnostics), node_(std::move(node)) {
  pnh.param("stale_after_s", stale_after_s_, stale_after_s_);
  if (!(std::isfinite(stale_after_s_) && stale_after_s_ > 0.0)) {
    throw ConfigError(pnh.resolveName("stale_after_s") +
                      ": must be a positive number of wall seconds");
  }
  timer_ = nh.createWallTimer(ros::WallDuration(std::min(1.0, stale_after_s_ / 2.0)),
                              &InputWatchdog::check, this);
}

void InputWatchdog::check(const ros::WallTimerEvent&) {
  if (health_.last_input_wall_s <= 0.0) return;  // not started yet: the handshake waits
  const double quiet = wallNow_s() - health_.last_input_wall_s;
  const bool was_stale = health_.stale;
  health_.stale = quiet > stale_after_s_;
  health_.stale_for_s = quiet;
  if (health_.stale) {
    if (!was_stale)
      ROS_ERROR("%s: inputs stale: nothing received for %.1f s", node_.c_str(), quiet);
    diagnostics_.force_update();
  } else if (was_stale) {
    ROS_INFO("%s: inputs back after %.1f s", node_.c_str(), quiet);
  }
}

void validateActuatorCommand(const cubesat_adcs::ActuatorCommand& m) {
  fromMsg(m.delivered_torque_B, "delivered_torque_B");
  fromMsg(m.jet_torque_B, "jet_torque_B");
  for (double h : m.h_dot_rw) {
    if (!std::isfinite(h)) throw BadMessage("h_dot_rw: non-finite element");
  }
  if (!(std::isfinite(m.propellant_rate) && m.propellant_rate >= 0.0)) {
    throw BadMessage("propellant_rate: must be finite and non-negative");
  }
}

Fault faultFromRequest(const cubesat_adcs::InjectFault::Request& req) {
  Fault f;
  if (req.kind > cubesat_adcs::InjectFault::Request::GYRO_BIAS_STEP) {
    throw std::invalid_argument("kind: unknown fault kind " + std::to_string(req.kind));
  }
  f.kind = static_cast<FaultKind>(req.kind);
  f.unit = req.unit;
  f.start_s = req.start;
  f.duration_s = req.duration == 0.0 ? std::numeric_limits<double>::infinity() : req.duration;
  f.bias_rad_s = Vec3(req.gyro_bias.x, req.gyro_bias.y, req.gyro_bias.z);
  validate(f);
  return f;
}

FaultInjector::FaultInjector(ros::NodeHandle& nh, const std::string& service,
                             const FaultSchedule& configured, std::set<FaultKind> kinds,
                             diagnostic_updater::Updater& diagnostics, std::string node)
    : kinds_(std::move(kinds)), node_(std::move(node)) {
  for (const Fault& f : configured.faults()) {
    if (kinds_.count(f.kind) != 0) schedule_.add(f);
  }
  if (!service.empty()) server_ = nh.advertiseService(service, &FaultInjector::onRequest, this);
  diagnostics.add("faults", this, &FaultInjector::diagnose);
}

FaultSchedule FaultInjector::at(double t_s, double dt_s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  now_s_ = t_s;
  next_tick_s_ = t_s + dt_s;
  dt_s_ = dt_s;
  return schedule_;
}

void FaultInjector::add(const cubesat_adcs::InjectFault::Request& req,
                        cubesat_adcs::InjectFault::Response& res) {
  try {
    Fault f = faultFromRequest(req);
    if (kinds_.count(f.kind) == 0) {
      throw std::invalid_argument(std::string("kind: ") + faultKindName(f.kind) +
                                  " is not injected by " + node_);
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    // On the tick grid (k dt, the very doubles the node's ticks use), and not before the
    // node's next tick.
    const double k_start =
        std::max(std::ceil(f.start_s / dt_s_ - 1e-9), std::round(next_tick_s_ / dt_s_));
    f.start_s = k_start * dt_s_;
    schedule_.add(f);
    res.accepted = true;
    res.start = f.start_s;
    res.reason = "scheduled: " + f.describe();
    ROS_WARN("%s: fault injected: %s", node_.c_str(), f.describe().c_str());
  } catch (const std::invalid_argument& e) {
    res.accepted = false;
    res.reason = e.what();
    ROS_WARN("%s: fault request refused: %s", node_.c_str(), e.what());
  }
}

bool FaultInjector::onRequest(cubesat_adcs::InjectFault::Request& req,
                              cubesat_adcs::InjectFault::Response& res) {
  add(req, res);
  return true;
}

void FaultInjector::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<Fault> active = schedule_.activeAt(now_s_);
  std::string list;
  for (const Fault& f : active) list += (list.empty() ? "" : "; ") + f.describe();
  stat.summary(active.empty() ? diagnostic_msgs::DiagnosticStatus::OK
                              : diagnostic_msgs::DiagnosticStatus::WARN,
               active.empty() ? "no active fault" : "injected fault active: " + list);
  stat.add("scheduled faults", schedule_.faults().size());
  stat.add("active faults", active.size());
  for (std::size_t i = 0; i < schedule_.faults().size(); ++i) {
    stat.add("fault " + std::to_string(i + 1), schedule_.faults()[i].describe());
  }
}

}  // namespace adcs::nodes
