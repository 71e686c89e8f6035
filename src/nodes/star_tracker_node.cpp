// star_tracker: the star tracker of the simulator side (StarTrackerStage). It measures the
// truth of every tick (sim/state, including an injected blackout) and publishes
// sensors/star_tracker with the truth's stamp.
#include <pluginlib/class_list_macros.hpp>

#include "plant_node_base.h"

namespace adcs::nodes {

class StarTrackerNode : public PlantNodeBase {
 public:
  StarTrackerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : PlantNodeBase(nh, pnh, names::node::kStarTracker), stage_(plant()) {
    pub_ = advertiseTick<cubesat_adcs::StarTrackerMeasurement>(names::topic::kStarTracker);
    subscribeTicks<cubesat_adcs::TruthState>(
        names::topic::kTruthState, [this](long k, TruthSample&& t) {
          runTick(k, [&] { publishShared(pub_, toMsg(stage_.measure(t), clock().stamp(k))); });
        });
    addStatus("availability", [this] { return stage_.report(); });
  }

 private:
  StarTrackerStage stage_;
  ros::Publisher pub_;
};

}  // namespace adcs::nodes

ADCS_NODE(StarTrackerNode, names::node::kStarTracker)
