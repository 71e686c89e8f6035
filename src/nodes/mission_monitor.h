// mission_monitor: ground-support view of a run (it may read sim/*; it is not flight
// software). Progress lines while the mission runs (sim time, mode, error angle, real-time
// factor) and, at the end, the same summary as adcs_sim, from the same statistics code.
#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>

#include <memory>
#include <string>

#include "cubesat_adcs/ActuatorCommand.h"
#include "cubesat_adcs/AttitudeEstimate.h"
#include "cubesat_adcs/StarTrackerMeasurement.h"
#include "cubesat_adcs/TorqueCommand.h"
#include "cubesat_adcs/TruthState.h"
#include "cubesat_adcs/core/mission/statistics.h"
#include "cubesat_adcs/nodes/common.h"

namespace adcs::nodes {

class MissionMonitorNode {
 public:
  MissionMonitorNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// Prints the summary if the run ended before its last tick.
  ~MissionMonitorNode();

 private:
  using Sync = message_filters::TimeSynchronizer<
      cubesat_adcs::TruthState, cubesat_adcs::TorqueCommand, cubesat_adcs::AttitudeEstimate,
      cubesat_adcs::StarTrackerMeasurement, cubesat_adcs::ActuatorCommand>;
  void onTick(const cubesat_adcs::TruthState::ConstPtr& state,
              const cubesat_adcs::TorqueCommand::ConstPtr& command,
              const cubesat_adcs::AttitudeEstimate::ConstPtr& estimate,
              const cubesat_adcs::StarTrackerMeasurement::ConstPtr& star_tracker,
              const cubesat_adcs::ActuatorCommand::ConstPtr& actuators);
  void finish();

  NodeConfig config_;
  TickClock clock_;
  long ticks_ = 0;
  std::string title_, summary_file_;
  std::unique_ptr<MissionStatistics> stats_;
  message_filters::Subscriber<cubesat_adcs::TruthState> state_sub_;
  message_filters::Subscriber<cubesat_adcs::TorqueCommand> command_sub_;
  message_filters::Subscriber<cubesat_adcs::AttitudeEstimate> estimate_sub_;
  message_filters::Subscriber<cubesat_adcs::StarTrackerMeasurement> st_sub_;
  message_filters::Subscriber<cubesat_adcs::ActuatorCommand> actuator_sub_;
  Sync sync_;
  std::unique_ptr<ReadyAnnouncer> ready_;
  std::optional<Mode> last_mode_;
  ros::WallTime wall_start_, last_progress_;
  long seen_ = 0;
  bool finished_ = false;
};

}  // namespace adcs::nodes
