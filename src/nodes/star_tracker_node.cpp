// star_tracker: the star tracker of the simulator side (StarTrackerStage). It measures the
// truth of every tick (sim/state, including an injected blackout) and publishes
// sensors/star_tracker with the truth's stamp.
#include <pluginlib/class_list_macros.hpp>

#include "node_base.h"

namespace adcs::nodes {

class StarTrackerNode : public NodeBase {
 public:
  StarTrackerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : NodeBase(nh, pnh, names::kStarTracker, NodeSide::kPlant), stage_(plant()) {
    pub_ = nh_.advertise<cubesat_adcs::StarTrackerMeasurement>(names::kStarTrackerTopic,
                                                               names::kTickQueue);
    state_ = input<cubesat_adcs::TruthState, TruthSample>(
        names::kTruthState, names::kTickQueue,
        [this](const cubesat_adcs::TruthState& m) { return fromMsg(m, clock()); },
        [this](long k, TruthSample&& truth) {
          const StarTrackerMeasurement m = stage_.measure(truth);
          (m.valid ? valid_ : blinded_)++;
          publishShared(pub_, toMsg(m, clock().stamp(k)));
          ++health_.accepted;
          tickDone();
        });
    diagnostics_.add("availability", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      const bool blackout = stage_.model().blackout();
      s.summary(blackout ? diagnostic_msgs::DiagnosticStatus::WARN
                         : diagnostic_msgs::DiagnosticStatus::OK,
                blackout        ? "blackout (injected fault)"
                : blinded_ == 0 ? "tracking"
                                : "blinded at times");
      s.add("valid samples", valid_);
      s.add("blinded samples", blinded_);
    });
    announceWhenConnected();
  }

 private:
  StarTrackerStage stage_;
  long valid_ = 0, blinded_ = 0;
  ros::Publisher pub_;
  std::unique_ptr<Input<cubesat_adcs::TruthState, TruthSample>> state_;
};

}  // namespace adcs::nodes

ADCS_NODE(StarTrackerNode)
