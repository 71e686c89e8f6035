// Flight-software nodes: estimator, mode manager and allocator. They see only sensors/*,
// fsw/* and actuators/* topics, never sim/*.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <tf2_ros/transform_broadcaster.h>

#include <map>
#include <memory>
#include <optional>

#include "cubesat_adcs/ActuatorCommand.h"
#include "cubesat_adcs/AttitudeEstimate.h"
#include "cubesat_adcs/GetStatus.h"
#include "cubesat_adcs/ModeStatus.h"
#include "cubesat_adcs/SetMode.h"
#include "cubesat_adcs/StarTrackerMeasurement.h"
#include "cubesat_adcs/TorqueCommand.h"
#include "cubesat_adcs/WheelMeasurement.h"
#include "cubesat_adcs/core/fsw/fault_detection.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/nodes/common.h"
#include "health.h"

namespace adcs::nodes {

/// Core estimate -> message, and back (the mode manager and allocator read it).
cubesat_adcs::AttitudeEstimate toMsg(const AttitudeEstimate& e, const ros::Time& stamp);
AttitudeEstimate fromMsg(const cubesat_adcs::AttitudeEstimate& m, double t_s);

/// Content checks of the flight software's inputs; each throws BadMessage naming the field.
void validateGyro(const sensor_msgs::Imu& m);
void validateStarTracker(const cubesat_adcs::StarTrackerMeasurement& m);
void validateAttitude(const cubesat_adcs::AttitudeEstimate& m);
void validateWheels(const cubesat_adcs::WheelMeasurement& m);
void validateTorqueCommand(const cubesat_adcs::TorqueCommand& m);

class EstimatorNode {
 public:
  EstimatorNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  using Sync =
      message_filters::TimeSynchronizer<sensor_msgs::Imu, cubesat_adcs::StarTrackerMeasurement>;
  void onSensors(const sensor_msgs::Imu::ConstPtr& gyro,
                 const cubesat_adcs::StarTrackerMeasurement::ConstPtr& st);
  void onCommand(const cubesat_adcs::ActuatorCommand::ConstPtr& msg);
  void drain();
  void process(long k, const sensor_msgs::Imu& gyro, const cubesat_adcs::StarTrackerMeasurement& st,
               const Vec3& T_p_B);

  NodeConfig config_;
  TickClock clock_;
  std::unique_ptr<AttitudeEstimator> estimator_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;
  GatedInput<sensor_msgs::Imu> gyro_in_;
  GatedInput<cubesat_adcs::StarTrackerMeasurement> st_in_;
  GatedInput<cubesat_adcs::ActuatorCommand> command_in_;
  Sync sync_;
  InputWatchdog watchdog_;
  ros::Publisher pub_;
  tf2_ros::TransformBroadcaster tf_;
  std::map<long, std::pair<sensor_msgs::Imu, cubesat_adcs::StarTrackerMeasurement>> pending_;
  std::map<long, Vec3> delivered_;  ///< T_p of the actuator command of each tick
  long last_tick_ = -1;
  /// Sensor ticks held back while the previous tick's actuator command has not arrived;
  /// beyond that the estimator goes on with the last delivered torque (a dead allocator
  /// must not stop the estimate). The replay waits longer: its commands all come, late.
  int command_wait_ticks_ = 2;
  Vec3 last_T_p_B_ = Vec3::Zero();
  std::unique_ptr<ReadyAnnouncer> ready_;
};

class ModeManagerNode {
 public:
  ModeManagerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  using Sync = message_filters::TimeSynchronizer<cubesat_adcs::AttitudeEstimate,
                                                 cubesat_adcs::WheelMeasurement>;
  void onInputs(const cubesat_adcs::AttitudeEstimate::ConstPtr& att,
                const cubesat_adcs::WheelMeasurement::ConstPtr& wheels);
  bool onSetMode(cubesat_adcs::SetMode::Request& req, cubesat_adcs::SetMode::Response& res);
  bool onGetStatus(cubesat_adcs::GetStatus::Request& req, cubesat_adcs::GetStatus::Response& res);
  void publishTransition(const Transition& t, bool commanded);

  NodeConfig config_;
  TickClock clock_;
  std::unique_ptr<ModeManager> manager_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;
  GatedInput<cubesat_adcs::AttitudeEstimate> att_in_;
  GatedInput<cubesat_adcs::WheelMeasurement> wheel_in_;
  Sync sync_;
  InputWatchdog watchdog_;
  ros::Publisher command_pub_, mode_pub_;
  ros::ServiceServer set_mode_srv_, status_srv_;
  cubesat_adcs::ModeStatus last_status_;
  double last_error_rad_ = 0.0;
  long ticks_ = 0;
  long last_tick_ = -1;
  double last_t_s_ = 0.0;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

class AllocatorNode {
 public:
  AllocatorNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  using Sync =
      message_filters::TimeSynchronizer<cubesat_adcs::TorqueCommand, cubesat_adcs::AttitudeEstimate,
                                        cubesat_adcs::WheelMeasurement>;
  void onInputs(const cubesat_adcs::TorqueCommand::ConstPtr& cmd,
                const cubesat_adcs::AttitudeEstimate::ConstPtr& att,
                const cubesat_adcs::WheelMeasurement::ConstPtr& wheels);

  void diagnoseActuators(diagnostic_updater::DiagnosticStatusWrapper& stat);

  NodeConfig config_;
  TickClock clock_;
  std::unique_ptr<Allocator> allocator_;
  std::unique_ptr<AllocatorFdir> fdir_;
  std::vector<std::string> fault_events_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;
  GatedInput<cubesat_adcs::TorqueCommand> cmd_in_;
  GatedInput<cubesat_adcs::AttitudeEstimate> att_in_;
  GatedInput<cubesat_adcs::WheelMeasurement> wheel_in_;
  Sync sync_;
  InputWatchdog watchdog_;
  ros::Publisher pub_;
  long last_tick_ = -1;
  double propellant_commanded_kg_ = 0.0;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

}  // namespace adcs::nodes
