// truth_dynamics: owns time. Publishes /clock, the truth state, the disturbances, the wheel
// tachometer and the frames at every tick, waits for the tick's actuator command (lockstep)
// and integrates the truth dynamics over the tick with it.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "cubesat_adcs/ActuatorCommand.h"
#include "cubesat_adcs/InjectFault.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/nodes/common.h"
#include "health.h"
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
  /// sim/inject_fault: jet and wheel faults here, sensor faults passed on to the sensor node.
  bool onInjectFault(cubesat_adcs::InjectFault::Request& req,
                     cubesat_adcs::InjectFault::Response& res);
  void publishApplied(long k, const ActuatorCommand& u);

  ros::NodeHandle nh_, pnh_;
  MapParamSource config_;
  PlantConfig plant_;
  TickClock clock_;
  std::unique_ptr<Environment> environment_;
  std::unique_ptr<TruthDynamics> truth_;
  TruthState state_;
  long ticks_ = 0;
  std::set<std::string> required_;

  ros::Publisher clock_pub_, state_pub_, disturbance_pub_, wheels_pub_, applied_pub_;
  ros::Subscriber command_sub_, ready_sub_;
  ros::ServiceServer inject_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  diagnostic_updater::Updater diagnostics_;
  FaultInjector faults_;

  std::mutex mutex_;
  std::condition_variable cv_;
  long awaited_tick_ = -1;                   // guarded by mutex_
  std::optional<ActuatorCommand> received_;  // guarded by mutex_
  double received_wall_s_ = 0.0;             // guarded by mutex_
  std::set<std::string> ready_;              // guarded by mutex_
  ActuatorCommand held_;
  long late_commands_ = 0, rejected_commands_ = 0, current_tick_ = 0;
  long paced_late_commands_ = 0;  ///< realtime_factor > 0: commands after their paced tick
  double wall_start_s_ = 0.0;
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace adcs::nodes
