// allocator: fault detection on the measurements and allocation of the commanded torque to
// the jets and wheels (AllocatorStage). It joins the torque command, the estimate and the
// wheel tachometers of each tick and publishes actuators/command, which the truth holds over
// the tick.
#include <pluginlib/class_list_macros.hpp>

#include "fsw_node_base.h"

namespace adcs::nodes {

class AllocatorNode : public FswNodeBase {
 public:
  AllocatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : FswNodeBase(nh, pnh, names::kAllocator), stage_(onboard()) {
    pub_ = advertiseTick<cubesat_adcs::ActuatorCommand>(names::kActuatorCommand);
    joinTicks<cubesat_adcs::TorqueCommand, cubesat_adcs::AttitudeEstimate,
              cubesat_adcs::WheelMeasurement>(
        {names::kTorqueCommand, names::kAttitude, names::kWheels},
        [this](long k, const TorqueCommand& c, const AttitudeEstimate& e,
               const WheelMeasurement& w) { runTick(k, [&] { tick(k, c, e, w); }); });
    addStatus("propellant", [this] { return stage_.propellantReport(); });
    addStatus("actuator health", [this] { return stage_.healthReport(); });
  }

 private:
  void tick(long k, const TorqueCommand& c, const AttitudeEstimate& e, const WheelMeasurement& w) {
    const AllocatorStageOutput out = stage_.update(k, c, e, w);
    for (const FaultDeclaration& event : out.fault_events) {
      ROS_WARN("allocator: t=%.1f s fault detection: %s", clock().time_s(k), event.text.c_str());
      diagnostics_.force_update();
    }
    publishShared(pub_, toMsg(out.command, clock().stamp(k)));
  }

  AllocatorStage stage_;
  ros::Publisher pub_;
};

}  // namespace adcs::nodes

ADCS_NODE(AllocatorNode, names::kAllocator)
