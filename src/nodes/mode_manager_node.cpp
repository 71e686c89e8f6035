// mode_manager: on-board guidance, the mode machine and the control law of the flight
// software (ModeStage). It joins the estimate and the wheel tachometers of each tick and
// publishes fsw/torque_command; every mode change goes on fsw/mode (latched) with its
// reason. Services: fsw/set_mode (commanded change, checked against the table) and
// fsw/get_status.
#include <cubesat_adcs/GetStatus.h>
#include <cubesat_adcs/SetMode.h>

#include <pluginlib/class_list_macros.hpp>

#include "node_base.h"

namespace adcs::nodes {

namespace {
ActuatorConfig actuatorsParam(const ros::NodeHandle& pnh) {
  std::string actuators = "wheels_and_jets";
  pnh.param<std::string>("actuators", actuators, actuators);
  try {
    return parseActuatorConfig(actuators);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(pnh.resolveName("actuators") + ": " + e.what());
  }
}
}  // namespace

class ModeManagerNode : public NodeBase {
 public:
  ModeManagerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kModeManager, NodeSide::kOnboard),
        stage_(onboard(), actuatorsParam(pnh)),
        join_([this](long k, const AttitudeEstimate& e, const WheelMeasurement& w) {
          onTick(k, e, w);
        }) {
    command_pub_ =
        nh_.advertise<cubesat_adcs::TorqueCommand>(names::kTorqueCommand, names::kTickQueue);
    mode_pub_ = nh_.advertise<cubesat_adcs::ModeStatus>(names::kMode, 10, true);
    attitude_ = input<cubesat_adcs::AttitudeEstimate, AttitudeEstimate>(
        names::kAttitude, names::kTickQueue,
        [this](const cubesat_adcs::AttitudeEstimate& m) { return fromMsg(m, clock()); },
        [this](long k, AttitudeEstimate&& e) { join_.add<0>(k, std::move(e)); });
    wheels_ = input<cubesat_adcs::WheelMeasurement, WheelMeasurement>(
        names::kWheels, names::kTickQueue,
        [](const cubesat_adcs::WheelMeasurement& m) { return fromMsg(m); },
        [this](long k, WheelMeasurement&& w) { join_.add<1>(k, std::move(w)); });
    set_mode_srv_ = nh_.advertiseService(names::kSetMode, &ModeManagerNode::onSetMode, this);
    status_srv_ = nh_.advertiseService(names::kGetStatus, &ModeManagerNode::onGetStatus, this);
    const Mode initial = stage_.manager().mode();
    last_status_ =
        toMsg(Transition{initial, initial, 0.0, "initial mode"}, clock().stamp(0), false);
    diagnostics_.add("mode", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      const ModeManager& m = stage_.manager();
      s.summary(m.mode() == Mode::SAFE ? diagnostic_msgs::DiagnosticStatus::WARN
                                       : diagnostic_msgs::DiagnosticStatus::OK,
                modeName(m.mode()));
      s.add("time in mode [s]", m.machine().timeInMode(last_t_s_));
      s.add("error angle [deg]", last_error_rad_ * kRadToDeg);
      s.add("actuator fault detected", m.stuckJetDetector().faultDetected());
    });
    announceWhenConnected();
  }

 private:
  void publishTransition(const Transition& t, bool commanded) {
    last_status_ = toMsg(t, clock().stamp(std::lround(t.t_s / clock().dt_s())), commanded);
    mode_pub_.publish(last_status_);
    ROS_INFO("mode_manager: t=%.1f s %s -> %s%s: %s", t.t_s, modeName(t.from), modeName(t.to),
             commanded ? " (commanded)" : "", t.reason.c_str());
  }

  void onTick(long k, const AttitudeEstimate& e, const WheelMeasurement& w) {
    try {
      const ModeOutput out = stage_.update(k, e, w);
      if (k == 0) mode_pub_.publish(last_status_);  // the initial mode, with the first input
      if (out.resumed) publishTransition(*out.resumed, false);
      const TorqueCommand& c = out.command;
      last_t_s_ = e.t_s;
      last_error_rad_ = c.error_angle_rad;
      if (c.transition) publishTransition(*c.transition, false);
      publishShared(command_pub_, toMsg(c, clock().stamp(k)));
      ++ticks_;
      ++health_.accepted;
    } catch (const std::invalid_argument& ex) {
      reject("tick " + std::to_string(k), ex);
    }
    tickDone();
  }

  bool onSetMode(cubesat_adcs::SetMode::Request& req, cubesat_adcs::SetMode::Response& res) {
    const std::lock_guard<std::mutex> lock(mutex());
    if (req.mode >= kModeCount) {
      res.accepted = false;
      res.reason = "mode: " + std::to_string(req.mode) + " is not a mode (0.." +
                   std::to_string(kModeCount - 1) + ")";
    } else {
      const CommandResult r = stage_.command(static_cast<Mode>(req.mode));
      res.accepted = r.accepted;
      res.reason = r.reason;
      if (r.transition) publishTransition(*r.transition, true);
    }
    res.mode = static_cast<std::uint8_t>(stage_.manager().mode());
    ROS_INFO("mode_manager: set_mode %u %s: %s", req.mode, res.accepted ? "accepted" : "refused",
             res.reason.c_str());
    return true;
  }

  bool onGetStatus(cubesat_adcs::GetStatus::Request&, cubesat_adcs::GetStatus::Response& res) {
    const std::lock_guard<std::mutex> lock(mutex());
    res.status = last_status_;
    res.time_in_mode = stage_.manager().machine().timeInMode(last_t_s_);
    res.error_angle = last_error_rad_;
    res.ticks = static_cast<std::uint64_t>(ticks_);
    return true;
  }

  ModeStage stage_;
  TickJoin<AttitudeEstimate, WheelMeasurement> join_;
  std::unique_ptr<Input<cubesat_adcs::AttitudeEstimate, AttitudeEstimate>> attitude_;
  std::unique_ptr<Input<cubesat_adcs::WheelMeasurement, WheelMeasurement>> wheels_;
  ros::Publisher command_pub_, mode_pub_;
  ros::ServiceServer set_mode_srv_, status_srv_;
  cubesat_adcs::ModeStatus last_status_;
  double last_error_rad_ = 0.0, last_t_s_ = 0.0;
  long ticks_ = 0;
};

}  // namespace adcs::nodes

ADCS_NODE(ModeManagerNode)
