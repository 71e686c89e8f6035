// Each node as a nodelet (all in one manager with in_process:=true). The node classes take
// their node handles in the constructor; these wrappers only construct them.
#include <nodelet/nodelet.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "fsw_nodes.h"
#include "mission_monitor.h"
#include "mission_recorder.h"
#include "sensor_nodes.h"
#include "truth_dynamics_node.h"

namespace adcs::nodes {

template <class Node>
class NodeletOf : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<Node>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("%s: cannot start: %s", getName().c_str(), e.what());
      throw;
    }
  }
  std::unique_ptr<Node> node_;
};

class TruthDynamicsNodelet : public NodeletOf<TruthDynamicsNode> {};
class GyroNodelet : public NodeletOf<GyroNode> {};
class StarTrackerNodelet : public NodeletOf<StarTrackerNode> {};
class EstimatorNodelet : public NodeletOf<EstimatorNode> {};
class ModeManagerNodelet : public NodeletOf<ModeManagerNode> {};
class AllocatorNodelet : public NodeletOf<AllocatorNode> {};
class MissionMonitorNodelet : public NodeletOf<MissionMonitorNode> {};
class MissionRecorderNodelet : public NodeletOf<MissionRecorderNode> {};

}  // namespace adcs::nodes

PLUGINLIB_EXPORT_CLASS(adcs::nodes::TruthDynamicsNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::nodes::GyroNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::nodes::StarTrackerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::nodes::EstimatorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::nodes::ModeManagerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::nodes::AllocatorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::nodes::MissionMonitorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::nodes::MissionRecorderNodelet, nodelet::Nodelet)
