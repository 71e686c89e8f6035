// Sim-side sensor nodes: the gyro (sensor_msgs/Imu, REP 145) and the star tracker. Each
// samples the truth state of every tick and publishes with the truth's stamp; each serves
// its own fault injection (sim/gyro/inject_fault, sim/star_tracker/inject_fault).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <memory>

#include "cubesat_adcs/TruthState.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/nodes/common.h"
#include "health.h"

namespace adcs::nodes {

/// Content checks of a truth state (the sensors' input); throws BadMessage naming the field.
void validateTruthState(const cubesat_adcs::TruthState& m);

class GyroNode {
 public:
  GyroNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onState(const cubesat_adcs::TruthState::ConstPtr& msg);
  NodeConfig config_;
  TickClock clock_;
  std::unique_ptr<GyroSampler> gyro_;
  double sigma_rad_s_;
  ros::Publisher pub_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;
  GatedInput<cubesat_adcs::TruthState> input_;
  InputWatchdog watchdog_;
  FaultInjector faults_;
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
  long valid_ = 0, blinded_ = 0;
  ros::Publisher pub_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;
  GatedInput<cubesat_adcs::TruthState> input_;
  InputWatchdog watchdog_;
  FaultInjector faults_;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

}  // namespace adcs::nodes
