// allocator: fault detection on the measurements and allocation of the commanded torque to
// the jets and wheels (AllocatorStage). It joins the torque command, the estimate and the
// wheel tachometers of each tick and publishes actuators/command, which the truth holds over
// the tick.
#include <pluginlib/class_list_macros.hpp>

#include "node_base.h"

namespace adcs::nodes {

class AllocatorNode : public NodeBase {
 public:
  AllocatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kAllocator, NodeSide::kOnboard),
        stage_(onboard()),
        join_([this](long k, const TorqueCommand& c, const AttitudeEstimate& e,
                     const WheelMeasurement& w) { onTick(k, c, e, w); }) {
    pub_ = nh_.advertise<cubesat_adcs::ActuatorCommand>(names::kActuatorCommand, names::kTickQueue);
    command_ = input<cubesat_adcs::TorqueCommand, TorqueCommand>(
        names::kTorqueCommand, names::kTickQueue,
        [this](const cubesat_adcs::TorqueCommand& m) { return fromMsg(m, clock()); },
        [this](long k, TorqueCommand&& c) { join_.add<0>(k, std::move(c)); });
    attitude_ = input<cubesat_adcs::AttitudeEstimate, AttitudeEstimate>(
        names::kAttitude, names::kTickQueue,
        [this](const cubesat_adcs::AttitudeEstimate& m) { return fromMsg(m, clock()); },
        [this](long k, AttitudeEstimate&& e) { join_.add<1>(k, std::move(e)); });
    wheels_ = input<cubesat_adcs::WheelMeasurement, WheelMeasurement>(
        names::kWheels, names::kTickQueue,
        [](const cubesat_adcs::WheelMeasurement& m) { return fromMsg(m); },
        [this](long k, WheelMeasurement&& w) { join_.add<2>(k, std::move(w)); });
    diagnostics_.add("propellant", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "commanded propellant");
      s.add("commanded propellant [g]", stage_.commandedPropellant_kg() * 1e3);
    });
    diagnostics_.add("actuator health", this, &AllocatorNode::diagnoseActuators);
    announceWhenConnected();
  }

 private:
  void onTick(long k, const TorqueCommand& c, const AttitudeEstimate& e,
              const WheelMeasurement& w) {
    try {
      const AllocatorStageOutput out = stage_.update(k, c, e, w);
      for (const std::string& event : out.fault_events) {
        ROS_WARN("allocator: t=%.1f s fault detection: %s", clock().time_s(k), event.c_str());
        fault_events_.push_back("t=" + std::to_string(clock().time_s(k)) + " s: " + event);
        diagnostics_.force_update();
      }
      publishShared(pub_, toMsg(out.command, clock().stamp(k)));
      ++health_.accepted;
    } catch (const std::invalid_argument& ex) {
      reject("tick " + std::to_string(k), ex);
    }
    tickDone();
  }

  void diagnoseActuators(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const Allocator& a = stage_.allocator();
    std::string jets, wheels;
    for (std::size_t i = 0; i < 4; ++i) {
      if (a.jetsStuckOn()[i]) jets += " jet_" + std::to_string(i + 1);
      if (a.wheelsFailed()[i]) wheels += " rw_" + std::to_string(i + 1);
    }
    if (jets.empty() && wheels.empty()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "all actuators healthy");
    } else {
      stat.summary(a.wheelsUsable() ? diagnostic_msgs::DiagnosticStatus::WARN
                                    : diagnostic_msgs::DiagnosticStatus::ERROR,
                   "accommodating actuator faults:" + jets + wheels);
    }
    stat.add("jets stuck open", jets.empty() ? "none" : jets.substr(1));
    stat.add("wheels failed", wheels.empty() ? "none" : wheels.substr(1));
    stat.add("wheels usable", a.wheelsUsable());
    stat.add("stuck-jet threshold [N m]", stage_.fdir().jets().threshold_Nm());
    for (std::size_t i = 0; i < fault_events_.size(); ++i) {
      stat.add("event " + std::to_string(i + 1), fault_events_[i]);
    }
  }

  AllocatorStage stage_;
  TickJoin<TorqueCommand, AttitudeEstimate, WheelMeasurement> join_;
  std::unique_ptr<Input<cubesat_adcs::TorqueCommand, TorqueCommand>> command_;
  std::unique_ptr<Input<cubesat_adcs::AttitudeEstimate, AttitudeEstimate>> attitude_;
  std::unique_ptr<Input<cubesat_adcs::WheelMeasurement, WheelMeasurement>> wheels_;
  ros::Publisher pub_;
  std::vector<std::string> fault_events_;
};

}  // namespace adcs::nodes

ADCS_NODE(AllocatorNode)
