// mode_manager: on-board guidance, the mode machine and the control law of the flight
// software (ModeStage). It joins the estimate, the wheel tachometers and the fault verdicts
// (fsw/faults) of each tick and
// publishes fsw/torque_command; every mode change goes on fsw/mode (latched) with its
// reason. Services: fsw/set_mode (commanded change, checked against the table) and
// fsw/get_status.
#include <cubesat_adcs/GetStatus.h>
#include <cubesat_adcs/SetMode.h>

#include <pluginlib/class_list_macros.hpp>

#include "fsw_node_base.h"

namespace adcs::nodes {

class ModeManagerNode : public FswNodeBase {
 public:
  ModeManagerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : FswNodeBase(nh, pnh, names::node::kModeManager),
        stage_(onboard(), param<std::string>("actuators", "wheels_and_jets", parseActuatorConfig)) {
    command_pub_ = advertiseTick<cubesat_adcs::TorqueCommand>(names::topic::kTorqueCommand);
    mode_pub_ = nh_.advertise<cubesat_adcs::ModeStatus>(names::topic::kMode, 10, true);
    joinTicks<cubesat_adcs::AttitudeEstimate, cubesat_adcs::WheelMeasurement,
              cubesat_adcs::FaultStatus>(
        {names::topic::kAttitude, names::topic::kWheels, names::topic::kFaults},
        [this](long k, const AttitudeEstimate& e, const WheelMeasurement& w, const FaultStatus& f) {
          runTick(k, [&] { tick(k, e, w, f); });
        });
    set_mode_srv_ =
        nh_.advertiseService(names::service::kSetMode, &ModeManagerNode::onSetMode, this);
    status_srv_ =
        nh_.advertiseService(names::service::kGetStatus, &ModeManagerNode::onGetStatus, this);
    addStatus("mode", [this] { return stage_.report(); });
  }

 private:
  void publishChange(const ModeChange& c) {
    mode_pub_.publish(toMsg(c, clock()));
    ROS_INFO("mode_manager: %s", describe(c.transition, c.commanded).c_str());
  }

  void tick(long k, const AttitudeEstimate& e, const WheelMeasurement& w, const FaultStatus& f) {
    // The initial mode (or the one commanded before), with the first input.
    if (k == 0) mode_pub_.publish(toMsg(stage_.lastChange(), clock()));
    const ModeOutput out = stage_.update(k, e, w, f);
    if (out.resumed) publishChange({*out.resumed, false});
    if (out.command.transition) publishChange({*out.command.transition, false});
    publishShared(command_pub_, toMsg(out.command, clock().stamp(k)));
  }

  bool onSetMode(cubesat_adcs::SetMode::Request& req, cubesat_adcs::SetMode::Response& res) {
    const std::lock_guard<std::mutex> lock(mutex());
    try {
      const CommandResult r = stage_.command(modeFromMsg(req.mode, "mode"));
      res.accepted = r.accepted;
      res.reason = r.reason;
      if (r.transition) publishChange(stage_.lastChange());
    } catch (const std::invalid_argument& e) {
      res.accepted = false;
      res.reason = e.what();
    }
    res.mode = static_cast<std::uint8_t>(stage_.manager().mode());
    ROS_INFO("mode_manager: set_mode %u %s: %s", req.mode, res.accepted ? "accepted" : "refused",
             res.reason.c_str());
    return true;
  }

  bool onGetStatus(cubesat_adcs::GetStatus::Request&, cubesat_adcs::GetStatus::Response& res) {
    const std::lock_guard<std::mutex> lock(mutex());
    res = statusMsg(stage_, clock());
    return true;
  }

  ModeStage stage_;
  ros::Publisher command_pub_, mode_pub_;
  ros::ServiceServer set_mode_srv_, status_srv_;
};

}  // namespace adcs::nodes

ADCS_NODE(ModeManagerNode, names::node::kModeManager)
