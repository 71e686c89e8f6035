// The whole loop in one process on one thread (mission.launch one_process:=true): the six
// nodes of the tick (truth, gyro, star tracker, estimator, mode manager, allocator) built
// side by side, each with its own private namespace (/truth_dynamics, ...) and name, all
// callbacks on roscpp's global queue served by this thread. Messages between them still go
// through roscpp publish/subscribe (intra-process: the shared pointer is handed over, no
// serialization), so the interfaces, gating and diagnostics are those of the other layouts;
// what goes away is the nodelet manager's hand-off of every callback to a worker thread
// (scripts/bench_floor measures both). ~nodes (default: the six) chooses which nodes run
// here (mission.launch adds mission_monitor when monitor:=true); the others can run as
// standalone processes on the same master.
// Exit status: 1 when a node cannot start, otherwise truth_dynamics' (3: mission aborted).
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>

#include "node_base.h"

int main(int argc, char** argv) {
  using namespace adcs::nodes;
  namespace names = adcs::names;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "adcs_graph");
  ros::NodeHandle nh, pnh("~");
  std::vector<std::string> wanted;
  if (!pnh.getParam("nodes", wanted)) {
    wanted = {names::kTruthDynamics, names::kGyro,        names::kStarTracker,
              names::kEstimator,     names::kModeManager, names::kAllocator};
  }
  // With the monitor here this process's output is the user's console (mission.launch):
  // the monitor prints the transitions and progress itself, so the nodes' INFO lines (the
  // same transitions again) stay out of it; warnings and errors still show.
  if (std::find(wanted.begin(), wanted.end(), names::kMissionMonitor) != wanted.end() &&
      ros::console::set_logger_level(ROSCONSOLE_DEFAULT_NAME, ros::console::levels::Warn)) {
    ros::console::notifyLoggerLevelsChanged();
  }
  std::vector<std::unique_ptr<NodeBase>> nodes;
  const NodeBase* truth = nullptr;
  for (const std::string& name : wanted) {
    const auto it = nodeFactories().find(name);
    if (it == nodeFactories().end()) {
      std::string known;
      for (const auto& [n, f] : nodeFactories()) known += (known.empty() ? "" : ", ") + n;
      reportStartupFailure("adcs_graph", pnh.resolveName("nodes") + ": unknown node '" + name +
                                             "' (known: " + known + ")");
      return 1;
    }
    try {
      nodes.push_back(it->second(nh, ros::NodeHandle("/" + name)));
    } catch (const std::exception& e) {
      reportStartupFailure(name, e.what());
      return 1;
    }
    if (name == names::kTruthDynamics) truth = nodes.back().get();
  }
  ros::spin();  // one thread: every callback of every node, in arrival order
  const int status = truth ? truth->exitCode() : 0;
  nodes.clear();
  return status;
}
