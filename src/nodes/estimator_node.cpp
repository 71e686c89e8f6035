// estimator: attitude determination of the flight software (EstimatorStage). It joins the
// gyro output and the star-tracker sample of each tick, pairs them with the torque the
// actuators delivered over the previous tick (actuators/command; EstimatorInputQueue), and
// publishes fsw/attitude, the estimator's health fsw/estimator_health (the MEKF's NIS and
// counters) and the tf frame body_est, placed where the on-board orbit puts the spacecraft.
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
        // Sensor ticks held back while the previous tick's actuator command is on its way;
        // the replay waits longer, as its commands all come, late.
        queue_(param("command_wait_ticks", 2, [](int n) { return EstimatorInputQueue(n); })) {
    pub_ = advertiseTick<cubesat_adcs::AttitudeEstimate>(names::kAttitude);
    health_pub_ = advertiseTick<cubesat_adcs::EstimatorHealth>(names::kEstimatorHealth);
    tf_pub_ = advertiseTf();
    joinTicks<sensor_msgs::Imu, cubesat_adcs::StarTrackerMeasurement>(
        {names::kGyroTopic, names::kStarTrackerTopic},
        [this](long k, const GyroMeasurement& g, const StarTrackerMeasurement& s) {
          queue_.addSensors(k, g, s);
          drain();
        });
    subscribeTicks<cubesat_adcs::ActuatorCommand>(names::kActuatorCommand,
                                                  [this](long k, ActuatorCommand&& c) {
                                                    queue_.addCommand(k, c.T_p_B);
                                                    drain();
                                                  });
    addStatus("attitude", [this] { return stage_.report(); });
  }

 private:
  void drain() {
    while (const std::optional<EstimatorInput> in = queue_.next(stage_.lastTick())) {
      runTick(in->tick, [&] {
        publish(in->tick, stage_.update(in->tick, in->gyro, in->star, in->T_p_previous_B));
      });
    }
  }

  void publish(long k, const AttitudeEstimate& e) {
    const ros::Time stamp = clock().stamp(k);
    publishShared(pub_, toMsg(e, stamp));
    publishShared(health_pub_, toMsg(stage_.health(), stamp));
    if (e.attitude_valid) publishTf(tf_pub_, {estimateTransform(e, orbit_.at(e.t_s).r_N, stamp)});
  }

  EstimatorStage stage_;
  KeplerOrbit orbit_;  ///< on-board orbit knowledge, for body_est's position
  EstimatorInputQueue queue_;
  ros::Publisher pub_;
  ros::Publisher health_pub_;
  ros::Publisher tf_pub_;
};

}  // namespace adcs::nodes

ADCS_NODE(EstimatorNode, names::kEstimator)
