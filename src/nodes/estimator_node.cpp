// estimator: attitude determination of the flight software (EstimatorStage). It joins the
// gyro output and the star-tracker sample of each tick and the torque the actuators
// delivered over the previous tick (actuators/command), and publishes fsw/attitude and the
// tf frame body_est, placed where the on-board orbit puts the spacecraft.
#include <geometry_msgs/TransformStamped.h>
#include <tf2_ros/transform_broadcaster.h>

#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/core/common/kepler.h"
#include "node_base.h"

namespace adcs::nodes {

class EstimatorNode : public NodeBase {
 public:
  EstimatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kEstimator, NodeSide::kOnboard),
        stage_(onboard()),
        orbit_(onboard().orbit),
        join_([this](long k, const GyroMeasurement& g, const StarTrackerMeasurement& s) {
          pending_.emplace(k, std::make_pair(g, s));
          drain();
        }) {
    // Sensor ticks held back while the previous tick's actuator command has not arrived;
    // beyond that the estimator goes on with the last delivered torque (a dead allocator
    // must not stop the estimate). The replay waits longer: its commands all come, late.
    pnh_.param("command_wait_ticks", command_wait_ticks_, command_wait_ticks_);
    if (command_wait_ticks_ < 0) {
      throw ConfigError(pnh_.resolveName("command_wait_ticks") + ": must not be negative");
    }
    pub_ = nh_.advertise<cubesat_adcs::AttitudeEstimate>(names::kAttitude, names::kTickQueue);
    gyro_ = input<sensor_msgs::Imu, GyroMeasurement>(
        names::kGyroTopic, names::kTickQueue, [](const sensor_msgs::Imu& m) { return fromMsg(m); },
        [this](long k, GyroMeasurement&& g) { join_.add<0>(k, std::move(g)); });
    star_ = input<cubesat_adcs::StarTrackerMeasurement, StarTrackerMeasurement>(
        names::kStarTrackerTopic, names::kTickQueue,
        [](const cubesat_adcs::StarTrackerMeasurement& m) { return fromMsg(m); },
        [this](long k, StarTrackerMeasurement&& s) { join_.add<1>(k, std::move(s)); });
    command_ = input<cubesat_adcs::ActuatorCommand, ActuatorCommand>(
        names::kActuatorCommand, names::kTickQueue,
        [](const cubesat_adcs::ActuatorCommand& m) { return fromMsg(m); },
        [this](long k, ActuatorCommand&& c) {
          delivered_[k] = c.T_p_B;
          drain();
        });
    diagnostics_.add("attitude", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      const AttitudeEstimate& e = stage_.estimator().estimate();
      s.summary(e.attitude_valid ? diagnostic_msgs::DiagnosticStatus::OK
                                 : diagnostic_msgs::DiagnosticStatus::WARN,
                e.attitude_source == AttitudeSource::STAR_TRACKER       ? "star tracker"
                : e.attitude_source == AttitudeSource::GYRO_PROPAGATION ? "gyro propagation"
                                                                        : "no attitude");
      s.add("time since fix [s]", e.time_since_fix_s);
      s.add("rejected star fixes", stage_.estimator().rejectedFixCount());
    });
    announceWhenConnected();
  }

 private:
  void drain() {
    while (!pending_.empty()) {
      const long k = pending_.begin()->first;
      Vec3 T_p = last_T_p_B_;
      const auto it = delivered_.find(k - 1);
      if (it != delivered_.end()) {
        T_p = it->second;
      } else if (stage_.lastTick() >= 0 &&
                 static_cast<long>(pending_.size()) <= command_wait_ticks_) {
        return;  // the previous tick's command is still on its way
      }
      const auto sample = pending_.begin()->second;
      pending_.erase(pending_.begin());
      process(k, sample.first, sample.second, T_p);
    }
    while (!delivered_.empty() && delivered_.begin()->first < stage_.lastTick()) {
      delivered_.erase(delivered_.begin());
    }
  }

  void process(long k, const GyroMeasurement& gyro, const StarTrackerMeasurement& star,
               const Vec3& T_p_B) {
    try {
      const AttitudeEstimate e = stage_.update(k, gyro, star, T_p_B);
      last_T_p_B_ = T_p_B;
      const ros::Time stamp = clock().stamp(k);
      publishShared(pub_, toMsg(e, stamp));
      if (e.attitude_valid) {
        geometry_msgs::TransformStamped tf;
        tf.header.stamp = stamp;
        tf.header.frame_id = names::kFrameEci;
        tf.child_frame_id = names::kFrameBodyEstimate;
        tf.transform.rotation = orientationMsg(e.A_BN);
        tf.transform.translation = toMsg(orbit_.at(e.t_s).r_N);
        tf_.sendTransform(tf);
      }
      ++health_.accepted;
    } catch (const std::invalid_argument& e) {
      reject("tick " + std::to_string(k), e);
    }
    tickDone();
  }

  EstimatorStage stage_;
  KeplerOrbit orbit_;  ///< on-board orbit knowledge, for body_est's position
  TickJoin<GyroMeasurement, StarTrackerMeasurement> join_;
  std::unique_ptr<Input<sensor_msgs::Imu, GyroMeasurement>> gyro_;
  std::unique_ptr<Input<cubesat_adcs::StarTrackerMeasurement, StarTrackerMeasurement>> star_;
  std::unique_ptr<Input<cubesat_adcs::ActuatorCommand, ActuatorCommand>> command_;
  ros::Publisher pub_;
  tf2_ros::TransformBroadcaster tf_;
  std::map<long, std::pair<GyroMeasurement, StarTrackerMeasurement>> pending_;
  std::map<long, Vec3> delivered_;  ///< T_p of the actuator command of each tick
  int command_wait_ticks_ = 2;
  Vec3 last_T_p_B_ = Vec3::Zero();
};

}  // namespace adcs::nodes

ADCS_NODE(EstimatorNode)
