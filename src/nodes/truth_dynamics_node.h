// truth_dynamics: owns time. Publishes /clock, the truth state, the disturbances, the wheel
// tachometer and the frames at every tick, waits for the tick's actuator command (lockstep)
// and integrates the truth dynamics over the tick with it.
#pragma once

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <condition_variable>
#include <diagnostic_updater/diagnostic_updater.h>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "cubesat_adcs/ActuatorCommand.h"
#include "cubesat_adcs/core/mission/scenario.h"
#include "cubesat_adcs/nodes/common.h"
#include "std_msgs/String.h"

namespace adcs::nodes {

class TruthDynamicsNode {
 public:
  /// Throws ConfigError naming the key on invalid configuration.
  TruthDynamicsNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~TruthDynamicsNode();

 private:
  void run();
  bool waitForGraph();
  void publishTick(long k);
  void publishStaticFrames();
  /// The command for tick k, or the held one after the timeout.
  ActuatorCommand commandFor(long k);
  void onCommand(const cubesat_adcs::ActuatorCommand::ConstPtr& msg);
  void onReady(const std_msgs::String::ConstPtr& msg);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  MapParamSource config_;
  PlantConfig plant_;
  TickClock clock_;
  std::unique_ptr<Environment> environment_;
  std::unique_ptr<TruthDynamics> truth_;
  TruthState state_;
  long ticks_ = 0;
  std::set<std::string> required_;

  ros::Publisher clock_pub_, state_pub_, disturbance_pub_, wheels_pub_;
  ros::Subscriber command_sub_, ready_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  diagnostic_updater::Updater diagnostics_;

  std::mutex mutex_;
  std::condition_variable cv_;
  long awaited_tick_ = -1;                        // guarded by mutex_
  std::optional<ActuatorCommand> received_;       // guarded by mutex_
  std::set<std::string> ready_;                   // guarded by mutex_
  ActuatorCommand held_;
  long late_commands_ = 0, rejected_commands_ = 0, current_tick_ = 0;
  double wall_start_s_ = 0.0;
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace adcs::nodes
