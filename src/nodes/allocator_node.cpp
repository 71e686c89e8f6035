// allocator: the accommodation of the fault verdicts and the allocation of the commanded
// torque to the jets and wheels (AllocatorStage). It joins the torque command, the estimate,
// the wheel tachometers and the fault verdicts (fsw/faults) of each tick and publishes the
// hardware command actuators/command (ActuatorCommand), which the truth holds over the tick,
// and its own record fsw/allocation (ActuationRecord: with the torque it expects delivered).
#include <pluginlib/class_list_macros.hpp>

#include "fsw_node_base.h"

namespace adcs::nodes {

class AllocatorNode : public FswNodeBase {
 public:
  AllocatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : FswNodeBase(nh, pnh, names::node::kAllocator), stage_(onboard()) {
    pub_ = advertiseTick<cubesat_adcs::ActuatorCommand>(names::topic::kActuatorCommand);
    allocation_pub_ = advertiseTick<cubesat_adcs::ActuationRecord>(names::topic::kAllocation);
    joinTicks<cubesat_adcs::TorqueCommand, cubesat_adcs::AttitudeEstimate,
              cubesat_adcs::WheelMeasurement, cubesat_adcs::FaultStatus>(
        {names::topic::kTorqueCommand, names::topic::kAttitude, names::topic::kWheels,
         names::topic::kFaults},
        [this](long k, const TorqueCommand& c, const AttitudeEstimate& e, const WheelMeasurement& w,
               const FaultStatus& f) { runTick(k, [&] { tick(k, c, e, w, f); }); });
    addStatus("propellant", [this] { return stage_.propellantReport(); });
    addStatus("actuator health", [this] { return stage_.healthReport(); });
  }

 private:
  void tick(long k, const TorqueCommand& c, const AttitudeEstimate& e, const WheelMeasurement& w,
            const FaultStatus& f) {
    const AllocatorStageOutput out = stage_.update(k, c, e, w, f);
    for (const FaultDeclaration& event : out.fault_events) {
      ROS_WARN("allocator: t=%.1f s accommodation: %s", clock().time_s(k), event.text.c_str());
      diagnostics_.force_update();
    }
    publishShared(allocation_pub_, recordMsg(out.command, clock().stamp(k)));
    publishShared(pub_, toMsg(out.command, clock().stamp(k)));
  }

  AllocatorStage stage_;
  ros::Publisher pub_, allocation_pub_;
};

}  // namespace adcs::nodes

ADCS_NODE(AllocatorNode, names::node::kAllocator)
