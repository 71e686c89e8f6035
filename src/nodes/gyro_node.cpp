// gyro: the rate gyro of the simulator side (GyroStage). It measures the truth of every
// tick (sim/state, including an injected bias step) and publishes sensors/gyro as
// sensor_msgs/Imu (REP 145) with the truth's stamp.
#include <pluginlib/class_list_macros.hpp>

#include "node_base.h"

namespace adcs::nodes {

class GyroNode : public NodeBase {
 public:
  GyroNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kGyro, NodeSide::kPlant), stage_(plant()) {
    pub_ = nh_.advertise<sensor_msgs::Imu>(names::kGyroTopic, names::kTickQueue);
    state_ = input<cubesat_adcs::TruthState, TruthSample>(
        names::kTruthState, names::kTickQueue,
        [this](const cubesat_adcs::TruthState& m) { return fromMsg(m, clock()); },
        [this](long k, TruthSample&& truth) {
          publishShared(pub_,
                        toMsg(stage_.measure(truth), clock().stamp(k), stage_.outputSigma_rad_s()));
          ++health_.accepted;
          tickDone();
        });
    announceWhenConnected();
  }

 private:
  GyroStage stage_;
  ros::Publisher pub_;
  std::unique_ptr<Input<cubesat_adcs::TruthState, TruthSample>> state_;
};

}  // namespace adcs::nodes

ADCS_NODE(GyroNode)
