// estimator: attitude determination (EstimatorStage) and fault detection (FaultStage, the
// one owner of the fault verdicts) of the flight software. It joins the gyro output, the
// star-tracker sample and the wheel tachometers of each tick, pairs them with the allocator's
// own record of the previous tick (fsw/allocation: the torque it delivered, the jets and
// wheels it commanded; PreviousCommandQueue), and publishes fsw/attitude, fsw/faults, the
// estimator's health fsw/estimator_health (the MEKF's NIS and counters) and the tf frame
// body_est, placed where the on-board orbit puts the spacecraft.
#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/graph/previous_command_queue.h"
#include "fsw_node_base.h"

namespace adcs::nodes {

/// The sensor samples of one tick, joined.
struct EstimatorSensors {
  GyroMeasurement gyro;
  StarTrackerMeasurement star;
  WheelMeasurement wheels;
};
/// Each tick's sensors with the allocator's command of the tick before (none before any).
using EstimatorInputQueue = PreviousCommandQueue<EstimatorSensors, std::optional<ActuatorCommand>>;

class EstimatorNode : public FswNodeBase {
 public:
  EstimatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : FswNodeBase(nh, pnh, names::node::kEstimator),
        stage_(onboard()),
        faults_(onboard()),
        orbit_(onboard().orbit),
        // Sensor ticks held back while the previous tick's actuator command is on its way;
        // the replay waits longer, as its commands all come, late.
        queue_(param("command_wait_ticks", 2,
                     [](int n) { return EstimatorInputQueue(n, std::nullopt); })) {
    pub_ = advertiseTick<cubesat_adcs::AttitudeEstimate>(names::topic::kAttitude);
    faults_pub_ = advertiseTick<cubesat_adcs::FaultStatus>(names::topic::kFaults);
    health_pub_ = advertiseTick<cubesat_adcs::EstimatorHealth>(names::topic::kEstimatorHealth);
    tf_pub_ = advertiseTf();
    joinTicks<sensor_msgs::Imu, cubesat_adcs::StarTrackerMeasurement,
              cubesat_adcs::WheelMeasurement>(
        {names::topic::kGyro, names::topic::kStarTracker, names::topic::kWheels},
        [this](long k, const GyroMeasurement& g, const StarTrackerMeasurement& s,
               const WheelMeasurement& w) {
          queue_.addInputs(k, {g, s, w});
          drain();
        });
    subscribeTicks<cubesat_adcs::ActuationRecord>(names::topic::kAllocation,
                                                  [this](long k, ActuatorCommand&& c) {
                                                    queue_.addCommand(k, std::move(c));
                                                    drain();
                                                  });
    addStatus("attitude", [this] { return stage_.report(); });
    addStatus("fault detection", [this] { return faults_.report(); });
  }

 private:
  void drain() {
    while (const std::optional<EstimatorInputQueue::Ready> in = queue_.next(stage_.lastTick())) {
      runTick(in->tick, [&] { tick(*in); });
    }
  }

  void tick(const EstimatorInputQueue::Ready& in) {
    // The torque of the last command known (as the headless runner: zero before any); the
    // fault detection tests against tick k-1's command only.
    const std::optional<ActuatorCommand>& u = in.previous_command;
    const AttitudeEstimate e =
        stage_.update(in.tick, in.inputs.gyro, in.inputs.star, u ? u->T_p_B : Vec3::Zero());
    const ActuatorCommand* previous = u && in.previous_is_last_tick ? &*u : nullptr;
    const FaultStatus& f = faults_.update(in.tick, e, in.inputs.wheels, previous);
    publish(in.tick, e);
    publishShared(faults_pub_, toMsg(f, clock().stamp(in.tick)));
    for (const FaultDeclaration& d : f.declared) {
      ROS_WARN("estimator: t=%.1f s fault detection: %s", d.t_s, d.text.c_str());
      diagnostics_.force_update();
    }
  }

  void publish(long k, const AttitudeEstimate& e) {
    const ros::Time stamp = clock().stamp(k);
    publishShared(pub_, toMsg(e, stamp));
    publishShared(health_pub_, toMsg(stage_.health(), stamp));
    if (e.attitude_valid) publishTf(tf_pub_, {estimateTransform(e, orbit_.at(e.t_s).r_N, stamp)});
  }

  EstimatorStage stage_;
  FaultStage faults_;
  KeplerOrbit orbit_;  ///< on-board orbit knowledge, for body_est's position
  EstimatorInputQueue queue_;
  ros::Publisher pub_, faults_pub_, health_pub_;
  ros::Publisher tf_pub_;
};

}  // namespace adcs::nodes

ADCS_NODE(EstimatorNode, names::node::kEstimator)
