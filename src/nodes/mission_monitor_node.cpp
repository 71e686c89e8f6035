// mission_monitor: ground-support view of a run (it may read sim/*; it is not flight
// software). It prints each mode transition as it happens (fsw/mode), a progress line
// every few seconds (sim time, mode, the error angle to the target or, while detumbling,
// the body rate) and at the end the same summary as adcs_sim, from the same statistics code
// (MissionStatistics). Its inputs are gated like every node's.
#include <cstdio>
#include <fstream>
#include <limits>
#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/mission/statistics.h"
#include "node_base.h"

namespace adcs::nodes {

class MissionMonitorNode : public NodeBase {
 public:
  MissionMonitorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kMissionMonitor, NodeSide::kPlant),
        ticks_(plant().ticks()),
        stats_(plant().orbitPeriod_s(), plant().mission.control_period_s),
        join_([this](long k, const TruthSample& s, const TorqueCommand& c,
                     const AttitudeEstimate& e, const StarTrackerMeasurement& st,
                     const ActuatorCommand& u) { onTick(k, s, c, e, st, u); }) {
    pnh_.param<std::string>("title", title_, "mission");
    pnh_.param<std::string>("summary_file", summary_file_, "");
    pnh_.param("progress_period_s", progress_period_s_, progress_period_s_);
    state_ = input<cubesat_adcs::TruthState, TruthSample>(
        names::kTruthState, names::kTickQueue,
        [this](const cubesat_adcs::TruthState& m) { return fromMsg(m, clock()); },
        [this](long k, TruthSample&& s) { join_.add<0>(k, std::move(s)); });
    command_ = input<cubesat_adcs::TorqueCommand, TorqueCommand>(
        names::kTorqueCommand, names::kTickQueue,
        [this](const cubesat_adcs::TorqueCommand& m) { return fromMsg(m, clock()); },
        [this](long k, TorqueCommand&& c) { join_.add<1>(k, std::move(c)); });
    estimate_ = input<cubesat_adcs::AttitudeEstimate, AttitudeEstimate>(
        names::kAttitude, names::kTickQueue,
        [this](const cubesat_adcs::AttitudeEstimate& m) { return fromMsg(m, clock()); },
        [this](long k, AttitudeEstimate&& e) { join_.add<2>(k, std::move(e)); });
    star_ = input<cubesat_adcs::StarTrackerMeasurement, StarTrackerMeasurement>(
        names::kStarTrackerTopic, names::kTickQueue,
        [](const cubesat_adcs::StarTrackerMeasurement& m) { return fromMsg(m); },
        [this](long k, StarTrackerMeasurement&& s) { join_.add<3>(k, std::move(s)); });
    actuators_ = input<cubesat_adcs::ActuatorCommand, ActuatorCommand>(
        names::kActuatorCommand, names::kTickQueue,
        [](const cubesat_adcs::ActuatorCommand& m) { return fromMsg(m); },
        [this](long k, ActuatorCommand&& u) { join_.add<4>(k, std::move(u)); });
    mode_sub_ = nh_.subscribe(names::kMode, 100, &MissionMonitorNode::onMode, this);
    announceWhenConnected();
    wall_start_s_ = last_progress_s_ = wallNow_s();
  }
  ~MissionMonitorNode() override { finish(); }

 private:
  void onMode(const cubesat_adcs::ModeStatus::ConstPtr& m) {
    const std::lock_guard<std::mutex> lock(mutex());
    if (m->mode == m->previous_mode) return;  // the initial mode
    std::printf("[%s] t=%8.1f s  %s -> %s%s: %s\n", title_.c_str(),
                m->header.stamp.toSec() - clock().stamp(0).toSec(),
                modeName(modeFromMsg(m->previous_mode, "previous_mode")), m->mode_name.c_str(),
                m->commanded ? " (commanded)" : "", m->reason.c_str());
    std::fflush(stdout);
  }

  void onTick(long k, const TruthSample& s, const TorqueCommand& c, const AttitudeEstimate& e,
              const StarTrackerMeasurement& st, const ActuatorCommand& u) {
    TickRecord r;
    r.t_s = s.t_s;
    r.truth = s.state;
    r.H_N_Nms = s.H_N_Nms;
    r.command = c;
    if (last_mode_ && *last_mode_ != c.mode)
      r.command.transition = Transition{*last_mode_, c.mode, r.t_s, ""};
    last_mode_ = c.mode;
    r.estimate = e;
    r.star_tracker = st;
    r.actuators = u;
    r.true_error_angle_rad = c.target == PointingTarget::NONE
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : errorAngle(s.state.A_BN, c.A_TN);
    r.estimation_error_rad = e.attitude_valid ? errorAngle(e.A_BN, s.state.A_BN)
                                              : std::numeric_limits<double>::quiet_NaN();
    stats_.add(r);
    ++seen_;
    const double now = wallNow_s();
    if (now - last_progress_s_ > progress_period_s_) {
      last_progress_s_ = now;
      char what[64];
      if (std::isfinite(r.true_error_angle_rad)) {
        std::snprintf(what, sizeof(what), "error %9.4f deg", r.true_error_angle_rad * kRadToDeg);
      } else {
        std::snprintf(what, sizeof(what), "|w| %9.4f deg/s", s.state.omega_BN_B.norm() * kRadToDeg);
      }
      std::printf("[%s] t = %8.1f / %.1f s  mode %-15s  %s  %.0fx real time\n", title_.c_str(),
                  r.t_s, clock().time_s(ticks_), modeName(c.mode), what,
                  r.t_s / std::max(now - wall_start_s_, 1e-9));
      std::fflush(stdout);
    }
    if (k + 1 >= ticks_) finish();
  }

  void finish() {
    if (finished_ || seen_ == 0) return;  // nothing to summarise (e.g. the graph never started)
    finished_ = true;
    const double wall = wallNow_s() - wall_start_s_;
    std::string text = formatSummary(stats_.summary(), title_);
    char line[200];
    std::snprintf(line, sizeof(line),
                  "  ticks seen by the monitor  %10ld of %ld\n  speed                      %10.0f "
                  "sim-s per wall-s (%.1f s wall)\n",
                  seen_, ticks_, clock().time_s(ticks_) / std::max(wall, 1e-9), wall);
    text += line;
    std::printf("%s", text.c_str());
    std::fflush(stdout);
    if (!summary_file_.empty()) std::ofstream(summary_file_) << text;
  }

  long ticks_;
  MissionStatistics stats_;
  TickJoin<TruthSample, TorqueCommand, AttitudeEstimate, StarTrackerMeasurement, ActuatorCommand>
      join_;
  std::unique_ptr<Input<cubesat_adcs::TruthState, TruthSample>> state_;
  std::unique_ptr<Input<cubesat_adcs::TorqueCommand, TorqueCommand>> command_;
  std::unique_ptr<Input<cubesat_adcs::AttitudeEstimate, AttitudeEstimate>> estimate_;
  std::unique_ptr<Input<cubesat_adcs::StarTrackerMeasurement, StarTrackerMeasurement>> star_;
  std::unique_ptr<Input<cubesat_adcs::ActuatorCommand, ActuatorCommand>> actuators_;
  ros::Subscriber mode_sub_;
  std::string title_, summary_file_;
  double progress_period_s_ = 5.0;
  std::optional<Mode> last_mode_;
  double wall_start_s_ = 0.0, last_progress_s_ = 0.0;
  long seen_ = 0;
  bool finished_ = false;
};

}  // namespace adcs::nodes

ADCS_NODE(MissionMonitorNode)
