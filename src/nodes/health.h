// Node health shared by the nodes: input acceptance (stamp and content checks before any
// message reaches a synchroniser or the core), counts for diagnostics, a wall-clock watchdog
// that reports stale inputs when the sim stops, and the fault-injection service of the
// simulator nodes.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <message_filters/pass_through.h>
#include <message_filters/subscriber.h>
#include <ros/ros.h>

#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "cubesat_adcs/ActuatorCommand.h"
#include "cubesat_adcs/InjectFault.h"
#include "cubesat_adcs/core/plant/faults.h"
#include "cubesat_adcs/nodes/common.h"

namespace adcs::nodes {

double wallNow_s();

/// Counts of what a node accepted and rejected, and when its inputs last arrived (wall
/// clock), reported through diagnostics.
struct InputHealth {
  long accepted = 0;
  long rejected = 0;
  std::string last_error;
  double last_input_wall_s = 0.0;  ///< 0: nothing received yet
  bool stale = false;              ///< set by the watchdog
  double stale_for_s = 0.0;
  /// Count a rejected input and warn (throttled) naming the node and what was rejected.
  void reject(const std::string& node, const std::string& what, const std::exception& e);
  void touch() { last_input_wall_s = wallNow_s(); }
  void report(diagnostic_updater::DiagnosticStatusWrapper& stat) const;
};

/// Stamp checks of one input topic: on the tick grid, newer than the last tick accepted on
/// it (stale and repeated stamps are refused), and at most max_lead_ticks after it (a stamp
/// far in the future would make every later real message look stale). The reference is the
/// input's own last tick, not the node's /clock: under load a node's sim clock can lag the
/// data by tens of ticks, since /clock arrives on a connection of its own. The first message
/// is taken as it comes (a node may join a running mission).
class TickGate {
 public:
  explicit TickGate(const TickClock& clock, long max_lead_ticks = 1000);
  /// The tick of the stamp; throws BadMessage naming header.stamp.
  long admit(const ros::Time& stamp) const;
  void accept(long k) { last_ = k; }
  long last() const { return last_; }

 private:
  TickClock clock_;
  long max_lead_;
  long last_ = -1;
};

/// A subscription whose messages are checked (TickGate plus `validate`, which throws
/// BadMessage naming the field) before they go on through `out()` to a synchroniser or a
/// callback; rejections are counted in `health`.
template <class M>
class GatedInput {
 public:
  using Validate = std::function<void(const M&)>;
  GatedInput(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue,
             const TickClock& clock, InputHealth& health, std::string node, Validate validate)
      : topic_(topic),
        node_(std::move(node)),
        gate_(clock),
        health_(health),
        validate_(std::move(validate)),
        sub_(nh, topic, queue, ros::TransportHints().tcpNoDelay()) {
    sub_.registerCallback(&GatedInput::onMessage, this);
  }
  message_filters::PassThrough<M>& out() { return out_; }
  ros::Subscriber subscriber() const { return sub_.getSubscriber(); }

 private:
  void onMessage(const boost::shared_ptr<const M>& msg) {
    health_.touch();
    try {
      const long k = gate_.admit(msg->header.stamp);
      validate_(*msg);
      gate_.accept(k);
    } catch (const std::invalid_argument& e) {
      health_.reject(node_, topic_, e);
      return;
    }
    out_.add(msg);
  }

  std::string topic_, node_;
  TickGate gate_;
  InputHealth& health_;
  Validate validate_;
  message_filters::Subscriber<M> sub_;
  message_filters::PassThrough<M> out_;
};

/// Publishes the diagnostics from a wall-clock timer while the inputs are stale (no message
/// for stale_after_s of wall time after the first one): when the truth stops, sim time
/// stops with it and the normal sim-time diagnostics would fall silent.
class InputWatchdog {
 public:
  InputWatchdog(ros::NodeHandle& nh, const ros::NodeHandle& pnh, InputHealth& health,
                diagnostic_updater::Updater& diagnostics, std::string node);

 private:
  void check(const ros::WallTimerEvent&);
  InputHealth& health_;
  diagnostic_updater::Updater& diagnostics_;
  std::string node_;
  double stale_after_s_ = 3.0;
  ros::WallTimer timer_;
};

/// The fault schedule of one simulator node, from mission/faults plus the requests to its
/// inject_fault service (kinds limited to `kinds`; no service when `service` is empty), with
/// a diagnostics task listing them.
class FaultInjector {
 public:
  FaultInjector(ros::NodeHandle& nh, const std::string& service, const FaultSchedule& configured,
                std::set<FaultKind> kinds, diagnostic_updater::Updater& diagnostics,
                std::string node);
  /// The schedule for the tick at t_s; records t_s as the node's current time. A requested
  /// start is moved up to the tick grid and to no earlier than the next tick, t_s + dt_s.
  FaultSchedule at(double t_s, double dt_s);
  /// Validate and schedule a request; the reply says what was scheduled or why not.
  void add(const cubesat_adcs::InjectFault::Request& req, cubesat_adcs::InjectFault::Response& res);

 private:
  bool onRequest(cubesat_adcs::InjectFault::Request& req, cubesat_adcs::InjectFault::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  std::set<FaultKind> kinds_;
  std::string node_;
  std::mutex mutex_;
  FaultSchedule schedule_;    // guarded by mutex_
  double next_tick_s_ = 0.0;  // guarded by mutex_
  double now_s_ = 0.0;        // guarded by mutex_
  double dt_s_ = 0.1;         // guarded by mutex_ (set by at())
  ros::ServiceServer server_;
};

/// Content checks of an actuator command (the truth's and the estimator's input); throws
/// BadMessage naming the field.
void validateActuatorCommand(const cubesat_adcs::ActuatorCommand& m);

/// Fault <-> service request.
Fault faultFromRequest(const cubesat_adcs::InjectFault::Request& req);

}  // namespace adcs::nodes
