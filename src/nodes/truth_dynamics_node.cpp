// truth_dynamics: owns time. Each tick it publishes /clock, the truth (sim/state), the
// disturbances, the wheel tachometers and the frames, then waits for the tick's actuator
// command from the allocator and integrates the truth over the tick with it (TruthStage).
// Event-driven: the command callback steps the truth and publishes the next tick, so one
// thread can carry a whole tick around the graph; a wall-clock timer holds the last command
// when none comes within mission/command_timeout_s. With realtime_factor r > 0 a pacing
// thread starts each tick at its paced wall time (Pacer).
#include <cubesat_adcs/MissionStatus.h>
#include <rosgraph_msgs/Clock.h>
#include <sys/prctl.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <condition_variable>
#include <pluginlib/class_list_macros.hpp>
#include <set>
#include <thread>

#include "cubesat_adcs/InjectFault.h"
#include "cubesat_adcs/core/mission/pacing.h"
#include "node_base.h"

namespace adcs::nodes {

class TruthDynamicsNode : public NodeBase {
 public:
  TruthDynamicsNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kTruthDynamics, NodeSide::kPlant), stage_(plant()) {
    std::vector<std::string> required(names::kRequiredNodes.begin(), names::kRequiredNodes.end());
    pnh_.param("required_nodes", required, required);
    pnh_.param("end_on_completion", end_on_completion_, end_on_completion_);
    required_.insert(required.begin(), required.end());
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>(names::kClock, names::kTickQueue);
    state_pub_ = nh_.advertise<cubesat_adcs::TruthState>(names::kTruthState, names::kTickQueue);
    disturbance_pub_ =
        nh_.advertise<cubesat_adcs::Disturbances>(names::kDisturbances, names::kTickQueue);
    wheels_pub_ = nh_.advertise<cubesat_adcs::WheelMeasurement>(names::kWheels, names::kTickQueue);
    applied_pub_ =
        nh_.advertise<cubesat_adcs::ActuatorCommand>(names::kAppliedCommand, names::kTickQueue);
    status_pub_ = nh_.advertise<cubesat_adcs::MissionStatus>(names::kMissionStatus, 1, true);
    command_ = input<cubesat_adcs::ActuatorCommand, ActuatorCommand>(
        names::kActuatorCommand, names::kTickQueue,
        [](const cubesat_adcs::ActuatorCommand& m) { return fromMsg(m); },
        [this](long k, ActuatorCommand&& u) { onCommand(k, u); });
    ready_sub_ = nh_.subscribe(names::kReady, 20, &TruthDynamicsNode::onReady, this);
    inject_srv_ =
        nh_.advertiseService(names::kInjectFault, &TruthDynamicsNode::onInjectFault, this);
    diagnostics_.add("lockstep", this, &TruthDynamicsNode::diagnoseLockstep);
    diagnostics_.add("faults", this, &TruthDynamicsNode::diagnoseFaults);
    static_tf_.sendTransform(staticFrameTransforms(plant(), clock().stamp(0)));
    publishStatus(cubesat_adcs::MissionStatus::WAITING, "waiting for the graph");
    // The command timeout is checked by a periodic timer rather than re-armed every tick:
    // arming a timer wakes the timer thread, one more thread hand-off per tick.
    const double timeout = plant().mission.command_timeout_s;
    timeout_timer_ = nh_.createWallTimer(ros::WallDuration(std::min(0.1, timeout / 10.0)),
                                         &TruthDynamicsNode::onTimeoutCheck, this);
    const MissionParams& mp = plant().mission;
    if (mp.realtime_factor > 0.0) {
      pacer_.emplace(mp.control_period_s, mp.realtime_factor, mp.pacing_jitter_limit_s,
                     mp.pacing_late_command_limit);
      pace_thread_ = std::thread(&TruthDynamicsNode::pace, this);
    }
    start_timer_ =
        nh_.createWallTimer(ros::WallDuration(0.05), &TruthDynamicsNode::onStartCheck, this);
    start_wall_s_ = wallNow_s();
  }

  ~TruthDynamicsNode() override {
    {
      const std::lock_guard<std::mutex> lock(mutex());
      quit_ = true;
    }
    pace_cv_.notify_one();
    if (pace_thread_.joinable()) pace_thread_.join();
  }

  int exitCode() const override { return aborted_ ? 3 : 0; }

 private:
  // ---- start-up: wait until every required node announced that its inputs are connected
  void onReady(const std_msgs::String::ConstPtr& msg) {
    const std::lock_guard<std::mutex> lock(mutex());
    ready_.insert(msg->data);
  }

  void onStartCheck(const ros::WallTimerEvent&) {
    const std::lock_guard<std::mutex> lock(mutex());
    bool all = command_->subscriber().getNumPublishers() > 0;
    std::string missing;
    for (const auto& name : required_) {
      if (ready_.count(name) == 0) {
        all = false;
        missing += " " + name;
      }
    }
    if (!all) {
      if (wallNow_s() - last_wait_log_s_ > 5.0 && wallNow_s() - start_wall_s_ > 5.0) {
        last_wait_log_s_ = wallNow_s();
        ROS_INFO("truth_dynamics: waiting for the graph:%s", missing.c_str());
      }
      return;
    }
    start_timer_.stop();
    ROS_INFO("truth_dynamics: graph ready, %ld ticks of %.3f s (realtime_factor %.1f)",
             stage_.ticks(), stage_.controlPeriod_s(), plant().mission.realtime_factor);
    wall_start_s_ = wallNow_s();
    if (pacer_) pacer_->start(wall_start_s_);
    running_ = true;
    publishStatus(cubesat_adcs::MissionStatus::RUNNING, "ticking");
    publishTick();
  }

  // ---- one tick
  void publishTick() {
    const TruthSample& t = stage_.sample();
    if (pacer_) pacer_->tickStarted(t.tick, wallNow_s());
    const ros::Time stamp = clock().stamp(t.tick);
    rosgraph_msgs::Clock c;
    c.clock = stamp;
    clock_pub_.publish(c);
    tf_.sendTransform(frameTransforms(t, stamp));
    WheelMeasurement w;
    w.h_rw_Nms = t.state.h_rw_Nms;
    publishShared(wheels_pub_, toMsg(w, stamp));
    publishShared(disturbance_pub_, disturbancesMsg(t, stamp));
    publishShared(state_pub_, toMsg(t, stamp));
    tick_published_wall_s_ = wallNow_s();
    awaiting_ = stage_.tick() < stage_.ticks();
  }

  void onCommand(long k, const ActuatorCommand& u) {
    if (finished_) return;  // the answer to the final state: nothing left to step
    if (!running_ || k != stage_.tick()) {
      reject("actuator command",
             BadMessage("tick " + std::to_string(k) + " while at tick " +
                        std::to_string(stage_.tick()) + " (stale, future or repeated)"));
      return;
    }
    ++health_.accepted;
    if (pacer_) pacer_->commandArrived(k, wallNow_s());
    advance(u);
  }

  void onTimeoutCheck(const ros::WallTimerEvent&) {
    const std::lock_guard<std::mutex> lock(mutex());
    if (!running_ || !awaiting_ ||
        wallNow_s() - tick_published_wall_s_ < plant().mission.command_timeout_s) {
      return;
    }
    ++held_commands_;
    ROS_WARN_THROTTLE(5.0,
                      "truth_dynamics: no actuator command for tick %ld within %.1f s: holding the "
                      "last one (%ld held)",
                      stage_.tick(), plant().mission.command_timeout_s, held_commands_);
    advance(held_);
  }

  // ---- real-time pacing: a thread of its own sleeps until pacing_spin_s before the next
  // tick is due, spins on the clock for the rest and starts the tick. Measured here
  // (docs/results.md "Speed"): a wake-up from sleep is now and then milliseconds late, a
  // spinning thread is not; and a ROS wall timer adds a second hand-off (timer thread, then
  // the callback queue's spinner).
  void pace() {
    prctl(PR_SET_TIMERSLACK, 1UL);  // 1 ns: the default 50 us slack would delay each wake-up
    std::unique_lock<std::mutex> lock(mutex());
    while (!quit_) {
      if (due_tick_ < 0) {
        pace_cv_.wait(lock);
        continue;
      }
      const double due = pacer_->due_s(due_tick_);
      const double wake = due - plant().mission.pacing_spin_s;
      if (wallNow_s() < wake) {
        pace_cv_.wait_until(lock, steadyTimePoint(wake));
        continue;
      }
      lock.unlock();
      while (wallNow_s() < due) {
      }
      lock.lock();
      if (quit_ || due_tick_ < 0) continue;
      due_tick_ = -1;
      publishTick();
    }
  }

  void advance(const ActuatorCommand& u) {
    awaiting_ = false;
    held_ = u;
    const long k = stage_.tick();
    const ActuatorCommand applied = stage_.step(u);
    publishShared(applied_pub_, toMsg(applied, clock().stamp(k)));
    const TruthState& s = stage_.sample().state;
    if (!(s.omega_BN_B.allFinite() && s.A_BN.allFinite())) {
      // Nothing sensible can follow: stop without publishing the bad state.
      finish(cubesat_adcs::MissionStatus::ABORTED,
             "the truth state became non-finite at tick " + std::to_string(k));
      return;
    }
    tickDone();
    if (stage_.tick() >= stage_.ticks()) {
      publishTick();  // the final state, for the monitor and the bag
      finish(cubesat_adcs::MissionStatus::COMPLETE, "mission complete");
      return;
    }
    if (pacer_ && wallNow_s() < pacer_->due_s(stage_.tick())) {
      due_tick_ = stage_.tick();  // the pacing thread starts it when it is due
      pace_cv_.notify_one();
      return;
    }
    publishTick();
  }

  void finish(std::uint8_t state, const std::string& reason) {
    running_ = false;
    finished_ = true;
    aborted_ = state == cubesat_adcs::MissionStatus::ABORTED;
    awaiting_ = false;
    timeout_timer_.stop();
    publishStatus(state, reason);
    diagnostics_.force_update();
    if (aborted_) {
      ROS_ERROR("truth_dynamics: mission aborted: %s", reason.c_str());
    } else {
      ROS_INFO(
          "truth_dynamics: %s at t = %.1f s (%ld commands held after the timeout, %ld after "
          "their paced tick, %ld rejected, %ld from untrusted publishers)",
          reason.c_str(), stage_.time_s(), held_commands_, lateCommands(), health_.rejected,
          health_.untrusted);
    }
    // Let the latched status reach its subscribers, then end the graph (unless the launch
    // front end, adcs_launch, ends it on the status).
    if (end_on_completion_) {
      end_timer_ = nh_.createWallTimer(
          ros::WallDuration(0.5), [](const ros::WallTimerEvent&) { ros::shutdown(); }, true);
    }
  }

  void publishStatus(std::uint8_t state, const std::string& reason) {
    cubesat_adcs::MissionStatus m;
    m.header.stamp = clock().stamp(stage_.tick());
    m.state = state;
    m.reason = reason;
    m.ticks_done = static_cast<std::uint64_t>(stage_.tick());
    m.ticks_total = static_cast<std::uint64_t>(stage_.ticks());
    m.commands_held = static_cast<std::uint64_t>(held_commands_);
    m.commands_rejected = static_cast<std::uint64_t>(health_.rejected);
    m.commands_untrusted = static_cast<std::uint64_t>(health_.untrusted);
    m.commands_late = static_cast<std::uint64_t>(lateCommands());
    const double wall = wallNow_s() - wall_start_s_;
    m.realtime_factor = running_ || state != cubesat_adcs::MissionStatus::WAITING
                            ? (wall > 0.0 ? stage_.time_s() / wall : 0.0)
                            : 0.0;
    if (pacer_) {
      const PacingReport r = pacer_->report();
      m.jitter_p50_us = r.jitter_p50_us;
      m.jitter_p99_us = r.jitter_p99_us;
      m.jitter_max_us = r.jitter_max_us;
      m.ticks_started_late = static_cast<std::uint64_t>(r.ticks_started_late);
      m.degraded = r.degraded;
      m.degraded_reason = r.degraded_reason;
    }
    status_pub_.publish(m);
  }

  // ---- faults: the whole schedule lives here; sensor faults travel with sim/state
  bool onInjectFault(cubesat_adcs::InjectFault::Request& req,
                     cubesat_adcs::InjectFault::Response& res) {
    const std::lock_guard<std::mutex> lock(mutex());
    try {
      const Fault f = stage_.schedule(fromMsg(req));
      res.accepted = true;
      res.start = f.start_s;
      res.reason = "scheduled: " + f.describe();
      ROS_WARN("truth_dynamics: fault injected: %s", f.describe().c_str());
    } catch (const std::invalid_argument& e) {
      res.accepted = false;
      res.reason = e.what();
      ROS_WARN("truth_dynamics: fault request refused: %s", e.what());
    }
    return true;
  }

  void diagnoseLockstep(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const double wall = wallNow_s() - wall_start_s_;
    const bool ok = held_commands_ == 0 && health_.rejected == 0 && lateCommands() == 0 &&
                    health_.untrusted == 0;
    stat.summary(
        ok ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN,
        held_commands_ == 0 ? "lockstep" : "late actuator commands held");
    stat.add("tick", stage_.tick());
    stat.add("sim time [s]", stage_.time_s());
    stat.add("late commands", held_commands_);
    stat.add("commands after their paced tick", lateCommands());
    stat.add("rejected commands", health_.rejected);
    stat.add("untrusted commands", health_.untrusted);
    stat.add("real-time factor", wall > 0.0 && wall_start_s_ > 0.0 ? stage_.time_s() / wall : 0.0);
    if (pacer_) {
      const PacingReport r = pacer_->report();
      stat.add("tick start jitter p50 [us]", r.jitter_p50_us);
      stat.add("tick start jitter p99 [us]", r.jitter_p99_us);
      stat.add("tick start jitter max [us]", r.jitter_max_us);
      stat.add("ticks started late", r.ticks_started_late);
    }
  }

  void diagnoseFaults(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const std::vector<Fault> active = stage_.faults().activeAt(stage_.time_s());
    std::string list;
    for (const Fault& f : active) list += (list.empty() ? "" : "; ") + f.describe();
    stat.summary(active.empty() ? diagnostic_msgs::DiagnosticStatus::OK
                                : diagnostic_msgs::DiagnosticStatus::WARN,
                 active.empty() ? "no active fault" : "injected fault active: " + list);
    stat.add("scheduled faults", stage_.faults().faults().size());
    stat.add("active faults", active.size());
    for (std::size_t i = 0; i < stage_.faults().faults().size(); ++i) {
      stat.add("fault " + std::to_string(i + 1), stage_.faults().faults()[i].describe());
    }
  }

  long lateCommands() const { return pacer_ ? pacer_->commandsLate() : 0; }

  static std::chrono::steady_clock::time_point steadyTimePoint(double s) {
    return std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(s)));
  }

  TruthStage stage_;
  std::set<std::string> required_, ready_;
  ros::Publisher clock_pub_, state_pub_, disturbance_pub_, wheels_pub_, applied_pub_, status_pub_;
  std::unique_ptr<Input<cubesat_adcs::ActuatorCommand, ActuatorCommand>> command_;
  ros::Subscriber ready_sub_;
  ros::ServiceServer inject_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::WallTimer start_timer_, timeout_timer_, end_timer_;
  ActuatorCommand held_;
  bool running_ = false, finished_ = false, aborted_ = false, end_on_completion_ = true;
  bool awaiting_ = false;  ///< a tick is published and its command not yet in
  long held_commands_ = 0;
  double start_wall_s_ = 0.0, wall_start_s_ = 0.0, last_wait_log_s_ = 0.0;
  double tick_published_wall_s_ = 0.0;
  std::optional<Pacer> pacer_;  ///< realtime_factor > 0 only
  std::thread pace_thread_;
  std::condition_variable pace_cv_;
  long due_tick_ = -1;  ///< the tick the pacing thread is to start (-1: none)
  bool quit_ = false;
};

}  // namespace adcs::nodes

ADCS_NODE(TruthDynamicsNode)
