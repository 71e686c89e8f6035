// mission_monitor: ground-support view of a run (it may read sim/*; it is not flight
// software). It prints each mode transition as it happens (fsw/mode), a progress line
// every few seconds (sim time, mode, the error angle to the target or, while detumbling,
// the body rate) and at the end the same summary as adcs_sim, from the same statistics code
// (MissionStatistics; the actuation is the allocator's record fsw/allocation, as in adcs_sim).
// Its inputs are gated like every node's.
#include <cstdio>
#include <fstream>
#include <pluginlib/class_list_macros.hpp>

#include "cubesat_adcs/core/mission/statistics.h"
#include "ground_node_base.h"

namespace adcs::nodes {

class MissionMonitorNode : public GroundNodeBase {
 public:
  MissionMonitorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : GroundNodeBase(nh, pnh, names::node::kMissionMonitor),
        ticks_(plant().ticks()),
        stats_(missionStatistics(plant())) {
    title_ = param<std::string>("title", "mission");
    summary_file_ = param<std::string>("summary_file", "");
    progress_period_s_ = param("progress_period_s", 5.0);
    joinTicks<cubesat_adcs::TruthState, cubesat_adcs::TorqueCommand, cubesat_adcs::AttitudeEstimate,
              cubesat_adcs::StarTrackerMeasurement, cubesat_adcs::ActuationRecord>(
        {names::topic::kTruthState, names::topic::kTorqueCommand, names::topic::kAttitude,
         names::topic::kStarTracker, names::topic::kAllocation},
        [this](long k, const TruthSample& s, const TorqueCommand& c, const AttitudeEstimate& e,
               const StarTrackerMeasurement& st,
               const ActuatorCommand& u) { onTick(k, s, c, e, st, u); });
    mode_sub_ = nh_.subscribe(names::topic::kMode, 100, &MissionMonitorNode::onMode, this);
    wall_start_s_ = last_progress_s_ = wallNow_s();
  }
  ~MissionMonitorNode() override { finish(); }

 private:
  void onMode(const cubesat_adcs::ModeStatus::ConstPtr& m) {
    const std::lock_guard<std::mutex> lock(mutex());
    if (m->mode == m->previous_mode) return;  // the initial mode
    try {
      const ModeChange c = fromMsg(*m, clock());
      std::printf("[%s] %s\n", title_.c_str(), describe(c.transition, c.commanded).c_str());
      std::fflush(stdout);
    } catch (const std::invalid_argument& e) {
      reject(names::topic::kMode, e);
    }
  }

  void onTick(long k, const TruthSample& s, const TorqueCommand& c, const AttitudeEstimate& e,
              const StarTrackerMeasurement& st, const ActuatorCommand& u) {
    const TickRecord r = tickRecord(s, st, e, c, u);
    stats_.add(r);
    ++seen_;
    const double now = wallNow_s();
    if (now - last_progress_s_ > progress_period_s_) {
      last_progress_s_ = now;
      std::printf("%s", formatProgress(title_, r.t_s, clock().time_s(ticks_), c.mode,
                                       r.true_error_angle_rad, s.state.omega_BN_B.norm(),
                                       r.t_s / std::max(now - wall_start_s_, 1e-9))
                            .c_str());
      std::fflush(stdout);
    }
    ++health_.accepted;
    diagnostics_.update();  // its input status, at the diagnostics' own rate
    if (k + 1 >= ticks_) finish();
  }

  void finish() {
    if (finished_ || seen_ == 0) return;  // nothing to summarise (e.g. the graph never started)
    finished_ = true;
    const std::string text =
        formatSummary(stats_.summary(), title_) +
        formatGraphFooter(seen_, ticks_, clock().time_s(ticks_), wallNow_s() - wall_start_s_);
    std::printf("%s", text.c_str());
    std::fflush(stdout);
    if (!summary_file_.empty()) std::ofstream(summary_file_) << text;
  }

  long ticks_;
  MissionStatistics stats_;
  ros::Subscriber mode_sub_;
  std::string title_, summary_file_;
  double progress_period_s_;
  double wall_start_s_ = 0.0, last_progress_s_ = 0.0;
  long seen_ = 0;
  bool finished_ = false;
};

}  // namespace adcs::nodes

ADCS_NODE(MissionMonitorNode, names::node::kMissionMonitor)
