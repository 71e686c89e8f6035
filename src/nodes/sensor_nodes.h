// Sim-side sensor nodes: the gyro (sensor_msgs/Imu, REP 145) and the star tracker. Each
// samples the truth state of every tick and publishes with the truth's stamp.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <memory>

#include "cubesat_adcs/TruthState.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/nodes/common.h"

namespace adcs::nodes {

/// Counts of what a node accepted and rejected, reported through diagnostics.
struct InputHealth {
  long accepted = 0;
  long rejected = 0;
  std::string last_error;
  /// Count a rejected input and warn (throttled) naming the node and what was rejected.
  void reject(const std::string& node, const std::string& what, const std::exception& e);
  void report(diagnostic_updater::DiagnosticStatusWrapper& stat) const;
};

class GyroNode {
 public:
  GyroNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onState(const cubesat_adcs::TruthState::ConstPtr& msg);
  NodeConfig config_;
  TickClock clock_;
  std::unique_ptr<GyroSampler> gyro_;
  double sigma_rad_s_;
  long last_tick_ = -1;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

class StarTrackerNode {
 public:
  StarTrackerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onState(const cubesat_adcs::TruthState::ConstPtr& msg);
  NodeConfig config_;
  TickClock clock_;
  std::unique_ptr<StarTrackerModel> tracker_;
  long last_tick_ = -1;
  long valid_ = 0, blinded_ = 0;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

}  // namespace adcs::nodes
