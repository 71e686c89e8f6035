#include "mission_monitor.h"

#include <cstdio>
#include <fstream>
#include <limits>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs::nodes {

namespace {
constexpr std::uint32_t kQueue = 50;
}

MissionMonitorNode::MissionMonitorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)),
      clock_(config_.clock),
      state_sub_(nh, "sim/state", kQueue, ros::TransportHints().tcpNoDelay()),
      command_sub_(nh, "fsw/torque_command", kQueue, ros::TransportHints().tcpNoDelay()),
      estimate_sub_(nh, "fsw/attitude", kQueue, ros::TransportHints().tcpNoDelay()),
      st_sub_(nh, "sensors/star_tracker", kQueue, ros::TransportHints().tcpNoDelay()),
      actuator_sub_(nh, "actuators/command", kQueue, ros::TransportHints().tcpNoDelay()),
      sync_(state_sub_, command_sub_, estimate_sub_, st_sub_, actuator_sub_, kQueue) {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  const double period = KeplerOrbit(plant.orbit).period_s();
  ticks_ = std::lround(missionDuration_s(plant.mission, flight.modes, period) /
                       plant.mission.control_period_s);
  stats_ = std::make_unique<MissionStatistics>(period, plant.mission.control_period_s);
  pnh.param<std::string>("title", title_, "mission");
  pnh.param<std::string>("summary_file", summary_file_, "");
  sync_.registerCallback(&MissionMonitorNode::onTick, this);
  ready_ = std::make_unique<ReadyAnnouncer>(
      nh, "mission_monitor",
      std::vector<ros::Subscriber>{state_sub_.getSubscriber(), command_sub_.getSubscriber(),
                                   estimate_sub_.getSubscriber(), st_sub_.getSubscriber(),
                                   actuator_sub_.getSubscriber()});
  wall_start_ = last_progress_ = ros::WallTime::now();
}

void MissionMonitorNode::onTick(const cubesat_adcs::TruthState::ConstPtr& state,
                                const cubesat_adcs::TorqueCommand::ConstPtr& command,
                                const cubesat_adcs::AttitudeEstimate::ConstPtr& estimate,
                                const cubesat_adcs::StarTrackerMeasurement::ConstPtr& star_tracker,
                                const cubesat_adcs::ActuatorCommand::ConstPtr& actuators) {
  TickRecord r;
  try {
    const long k = clock_.tickOf(state->header.stamp);
    r.t_s = clock_.time_s(k);
    r.truth.t_s = r.t_s;
    r.truth.A_BN = dcmFromArray(state->A_BN, "sim/state.A_BN");
    r.truth.omega_BN_B = fromMsg(state->omega_BN_B, "sim/state.omega_BN_B");
    for (int i = 0; i < 4; ++i) r.truth.h_rw_Nms(i) = state->h_rw[static_cast<std::size_t>(i)];
    r.truth.propellant_used_kg = state->propellant_used;
    if (command->mode >= kModeCount) throw BadMessage("fsw/torque_command.mode: unknown");
    r.command.mode = static_cast<Mode>(command->mode);
    r.command.target = static_cast<PointingTarget>(command->target);
    r.command.A_TN = dcmFromArray(command->A_TN, "fsw/torque_command.A_TN");
    if (last_mode_ && *last_mode_ != r.command.mode) {
      r.command.transition = Transition{*last_mode_, r.command.mode, r.t_s, ""};
    }
    last_mode_ = r.command.mode;
    r.star_tracker.valid = star_tracker->valid;
    r.actuators.propellant_rate_kg_s = actuators->propellant_rate;
    r.true_error_angle_rad = r.command.target == PointingTarget::NONE
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : errorAngle(r.truth.A_BN, r.command.A_TN);
    r.estimation_error_rad =
        estimate->attitude_valid
            ? errorAngle(dcmFromArray(estimate->A_BN, "fsw/attitude.A_BN"), r.truth.A_BN)
            : std::numeric_limits<double>::quiet_NaN();
  } catch (const std::invalid_argument& e) {
    ROS_WARN_THROTTLE(5.0, "mission_monitor: skipped a tick: %s", e.what());
    return;
  }
  stats_->add(r);
  ++seen_;
  if (clock_.tickOf(state->header.stamp) + 1 >= ticks_) finish();
  const ros::WallTime now = ros::WallTime::now();
  if ((now - last_progress_).toSec() > 5.0) {
    last_progress_ = now;
    const double wall = (now - wall_start_).toSec();
    std::printf("[%s] t = %8.1f / %.1f s  mode %-15s  error %9.4f deg  %.0fx real time\n",
                title_.c_str(), r.t_s, clock_.time_s(ticks_), modeName(r.command.mode),
                r.true_error_angle_rad * kRadToDeg, r.t_s / std::max(wall, 1e-9));
    std::fflush(stdout);
  }
}

MissionMonitorNode::~MissionMonitorNode() { finish(); }

void MissionMonitorNode::finish() {
  if (finished_) return;
  finished_ = true;
  const double wall = (ros::WallTime::now() - wall_start_).toSec();
  std::string text = formatSummary(stats_->summary(), title_);
  char line[160];
  std::snprintf(line, sizeof(line),
                "  ticks seen by the monitor  %10ld of %ld\n  speed                      %10.0f "
                "sim-s per wall-s (%.1f s wall)\n",
                seen_, ticks_, clock_.time_s(ticks_) / std::max(wall, 1e-9), wall);
  text += line;
  std::printf("%s", text.c_str());
  std::fflush(stdout);
  if (!summary_file_.empty()) std::ofstream(summary_file_) << text;
}

}  // namespace adcs::nodes
