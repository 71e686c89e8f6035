// gyro: the rate gyro of the simulator side (GyroStage). It measures the truth of every
// tick (sim/state, including an injected bias step) and publishes sensors/gyro as
// sensor_msgs/Imu (REP 145) with the truth's stamp.
#include <pluginlib/class_list_macros.hpp>

#include "plant_node_base.h"

namespace adcs::nodes {

class GyroNode : public PlantNodeBase {
 public:
  GyroNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : PlantNodeBase(nh, pnh, names::node::kGyro), stage_(plant()) {
    pub_ = advertiseTick<sensor_msgs::Imu>(names::topic::kGyro);
    subscribeTicks<cubesat_adcs::TruthState>(names::topic::kTruthState, [this](long k,
                                                                               TruthSample&& t) {
      runTick(k, [&] {
        publishShared(pub_, toMsg(stage_.measure(t), clock().stamp(k), stage_.outputSigma_rad_s()));
      });
    });
  }

 private:
  GyroStage stage_;
  ros::Publisher pub_;
};

}  // namespace adcs::nodes

ADCS_NODE(GyroNode, names::node::kGyro)
