// truth_dynamics: owns time. Each tick it publishes /clock, the truth (sim/state), the
// disturbances, the wheel tachometers (WheelTachometerStage) and the frames, then waits for
// the tick's actuator command and integrates the truth over the tick with it (TruthStage).
// Event-driven: the command callback steps the truth and publishes the next tick, so one
// thread carries a tick around the graph; a wall-clock timer holds the last command when none
// comes within mission/command_timeout_s and aborts after mission/fsw_lost_timeout_s. With
// realtime_factor r > 0 a pacing thread starts each tick at its paced wall time (PaceThread;
// the bookkeeping is Lockstep's). A recorded run runs at most mission/record_window_ticks
// ahead of the bag (adcs/recorder_status) and completes once the bag holds the final tick.
#include <std_msgs/String.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/InjectFault.h"
#include "cubesat_adcs/core/mission/lockstep.h"
#include "pace_thread.h"
#include "plant_node_base.h"

namespace adcs::nodes {

class TruthDynamicsNode : public PlantNodeBase {
 public:
  TruthDynamicsNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : PlantNodeBase(nh, pnh, names::node::kTruthDynamics),
        stage_(plant()),
        lockstep_(param("required_nodes", std::vector<std::string>(names::kRequiredNodes.begin(),
                                                                   names::kRequiredNodes.end())),
                  stage_.ticks(), plant().mission, plant().control_period_s,
                  names::node::kMissionRecorder) {
    end_on_completion_ = param("end_on_completion", true);
    clock_pub_ = advertiseTick<rosgraph_msgs::Clock>(names::topic::kClock);
    tf_pub_ = advertiseTf();
    state_pub_ = advertiseTick<cubesat_adcs::TruthState>(names::topic::kTruthState);
    disturbance_pub_ = advertiseTick<cubesat_adcs::Disturbances>(names::topic::kDisturbances);
    wheels_pub_ = advertiseTick<cubesat_adcs::WheelMeasurement>(names::topic::kWheels);
    applied_pub_ = advertiseTick<cubesat_adcs::ActuationRecord>(names::topic::kAppliedCommand);
    status_pub_ = nh_.advertise<cubesat_adcs::MissionStatus>(names::topic::kMissionStatus, 1, true);
    subscribeTicks<cubesat_adcs::ActuatorCommand>(
        names::topic::kActuatorCommand, [this](long k, ActuatorCommand&& u) { onCommand(k, u); });
    ready_sub_ = nh_.subscribe<std_msgs::String>(names::topic::kReady, 20,
                                                 [this](const std_msgs::String::ConstPtr& m) {
                                                   const std::lock_guard<std::mutex> lock(mutex());
                                                   lockstep_.ready(m->data);
                                                 });
    if (lockstep_.recorded()) {  // the recorder's progress lets a held tick (or the end) go
      subscribeFrom<cubesat_adcs::RecorderStatus>(
          names::topic::kRecorderStatus, names::node::kMissionRecorder,
          [this](const RecordProgress& p) {
            if (!lockstep_.finished())
              go(lockstep_.recorderProgress(p, stage_.tick(), wallNow_s()));
          });
    }
    inject_srv_ =
        nh_.advertiseService(names::service::kInjectFault, &TruthDynamicsNode::onInjectFault, this);
    addStatus("lockstep", [this] {
      return lockstep_.report(stage_.tick(), stage_.time_s(), wallNow_s(), health_);
    });
    addStatus("faults", [this] { return stage_.faults().report(stage_.time_s()); });
    static_tf_.sendTransform(staticFrameTransforms(plant(), clock().stamp(0)));
    publishStatus();
    // The command timeout is checked by a periodic timer rather than re-armed every tick:
    // arming a timer wakes the timer thread, one more thread hand-off per tick.
    timeout_timer_ = nh_.createWallTimer(
        ros::WallDuration(std::min(0.1, plant().mission.command_timeout_s / 10.0)),
        &TruthDynamicsNode::onTimeoutCheck, this);
    if (lockstep_.paced()) {
      pacer_.emplace(
          mutex(), plant().mission.pacing_spin_s, [this](long k) { return lockstep_.due_s(k); },
          [this](long) { publishTick(); });
    }
    start_timer_ =
        nh_.createWallTimer(ros::WallDuration(0.05), &TruthDynamicsNode::onStartCheck, this);
  }

  int exitCode() const override { return lockstep_.aborted() ? 3 : 0; }

 private:
  // ---- start-up: wait until every required node announced that its inputs are connected
  void onStartCheck(const ros::WallTimerEvent&) {
    const std::lock_guard<std::mutex> lock(mutex());
    if (!lockstep_.canStart(inputsConnected())) {
      ROS_INFO_DELAYED_THROTTLE(5.0, "truth_dynamics: waiting for the graph: %s",
                                lockstep_.missing().c_str());
      return;
    }
    start_timer_.stop();
    ROS_INFO("truth_dynamics: graph ready, %ld ticks of %.3f s (realtime_factor %.1f)",
             stage_.ticks(), stage_.controlPeriod_s(), plant().mission.realtime_factor);
    lockstep_.start(wallNow_s());
    publishStatus();
    publishTick();
  }

  // ---- one tick
  void publishTick() {
    const TruthSample& t = stage_.sample();
    lockstep_.tickStarted(t.tick, wallNow_s());
    const ros::Time stamp = clock().stamp(t.tick);
    clock_pub_.publish(clockMsg(stamp));
    publishTf(tf_pub_, frameTransforms(t, stamp));
    publishShared(wheels_pub_, toMsg(tachometers_.measure(t), stamp));
    publishShared(disturbance_pub_, disturbancesMsg(t, stamp));
    publishShared(state_pub_, toMsg(t, stamp));
  }

  void onCommand(long k, const ActuatorCommand& u) {
    // The answer to the final state: nothing left to step.
    if (lockstep_.ended(stage_.tick())) return;
    const std::string refused = lockstep_.refuse(k, stage_.tick());
    if (!refused.empty()) {
      reject("actuator command", BadMessage(refused));
      return;
    }
    ++health_.accepted;
    lockstep_.commandAccepted(k, wallNow_s());
    advance(u);
  }

  void onTimeoutCheck(const ros::WallTimerEvent&) {
    const std::lock_guard<std::mutex> lock(mutex());
    if (lockstep_.recorderOverdue(wallNow_s())) {
      return finish(RunState::kAborted, lockstep_.recorderFailure(wallNow_s()));
    }
    if (lockstep_.fswLost(wallNow_s())) {
      return finish(RunState::kAborted, lockstep_.fswLostReason(wallNow_s()));
    }
    if (!lockstep_.commandOverdue(wallNow_s())) return;
    lockstep_.holdCommand();
    ROS_WARN_THROTTLE(5.0,
                      "truth_dynamics: no actuator command for tick %ld within %.1f s: holding the "
                      "last one (%ld held)",
                      stage_.tick(), plant().mission.command_timeout_s, lockstep_.commandsHeld());
    advance(held_);
  }

  void advance(const ActuatorCommand& u) {
    lockstep_.stepped();
    held_ = u;
    const long k = stage_.tick();
    const ActuatorCommand applied = stage_.step(u);
    publishShared(applied_pub_, recordMsg(applied, clock().stamp(k)));
    diagnostics_.update();
    const TruthState& s = stage_.sample().state;
    go(lockstep_.afterStep(stage_.tick(), s.omega_BN_B.allFinite() && s.A_BN.allFinite(),
                           wallNow_s()));
  }

  /// Go on as `next` says (kRecorder: wait for the recorder's progress).
  void go(Lockstep::Next next) {
    switch (next) {
      case Lockstep::Next::kAbort:  // a bad state is not published
        return finish(RunState::kAborted, lockstep_.abortReason());
      case Lockstep::Next::kFinalState:  // for the monitor and the bag; complete once in it
        publishTick();
        return go(lockstep_.mayComplete(wallNow_s()) ? Lockstep::Next::kComplete
                                                     : Lockstep::Next::kRecorder);
      case Lockstep::Next::kComplete:
        return finish(RunState::kComplete, "mission complete");
      case Lockstep::Next::kPaced:  // the pacing thread starts it when it is due
        return pacer_->schedule(stage_.tick());
      case Lockstep::Next::kNow:
        return publishTick();
      case Lockstep::Next::kRecorder:
        return;
    }
  }

  void finish(RunState state, const std::string& reason) {
    lockstep_.finish(state, reason);
    timeout_timer_.stop();
    publishStatus();
    diagnostics_.force_update();
    if (lockstep_.aborted()) {
      ROS_ERROR("truth_dynamics: mission aborted: %s", reason.c_str());
    } else {
      ROS_INFO("truth_dynamics: %s", lockstep_.summaryLine(stage_.time_s(), health_).c_str());
    }
    // Let the latched status reach its subscribers, then end the graph (unless the launch
    // front end, adcs_launch, ends it on the status).
    if (end_on_completion_) endGraphAfter(0.5);
  }

  void publishStatus() {
    status_pub_.publish(
        toMsg(lockstep_.status(stage_.tick(), stage_.time_s(), wallNow_s(), health_),
              clock().stamp(stage_.tick())));
  }

  bool onInjectFault(cubesat_adcs::InjectFault::Request& req,
                     cubesat_adcs::InjectFault::Response& res) {
    const std::lock_guard<std::mutex> lock(mutex());
    try {
      res = faultReply(stage_.schedule(fromMsg(req)));
    } catch (const std::invalid_argument& e) {
      res = faultReply(std::nullopt, e.what());
    }
    ROS_WARN("truth_dynamics: fault request %s: %s", res.accepted ? "accepted" : "refused",
             res.reason.c_str());
    return true;
  }

  TruthStage stage_;
  WheelTachometerStage tachometers_;
  Lockstep lockstep_;
  ros::Publisher clock_pub_, tf_pub_, state_pub_, disturbance_pub_, wheels_pub_, applied_pub_,
      status_pub_;
  ros::Subscriber ready_sub_;
  ros::ServiceServer inject_srv_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::WallTimer start_timer_, timeout_timer_;
  ActuatorCommand held_;
  bool end_on_completion_;
  std::optional<PaceThread> pacer_;  ///< paced runs only; last member: stops first
};

}  // namespace adcs::nodes

ADCS_NODE(TruthDynamicsNode, names::node::kTruthDynamics)
