// The entry point of every node process. Built twice over:
// - adcs_graph, the whole loop in one process on one thread (mission.launch
//   one_process:=true): the six nodes of the tick (truth, gyro, star tracker, estimator, mode
//   manager, allocator) built side by side, each with its own private namespace
//   (/truth_dynamics, ...), all callbacks on roscpp's global queue served by this thread.
//   Messages between them still go through roscpp publish/subscribe (intra-process: the
//   shared pointer is handed over, no serialization), so the interfaces, gating and
//   diagnostics are those of the other layouts; what goes away is the nodelet manager's
//   hand-off of every callback to a worker thread (scripts/bench_floor measures both). ~nodes
//   (default: the six) chooses which nodes run here (mission.launch adds mission_monitor
//   when monitor:=true); the others can run as standalone processes on the same master.
// - <name>_node (ADCS_NODE_NAME set by CMakeLists.txt): that one node, one process each (the
//   HIL picture), its private namespace the process's own (~).
// Exit status: 1 when a node cannot start (the message names the parameter), otherwise the
// first non-zero status of a node (truth_dynamics: 3 when the mission was aborted).
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>

#include "node_base.h"

int main(int argc, char** argv) {
  using namespace adcs::nodes;
  namespace names = adcs::names;
  // Line-buffered output, so progress and transitions reach a log file as they happen.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
#ifdef ADCS_NODE_NAME
  const bool standalone = true;
  const char* process = ADCS_NODE_NAME;
  ros::init(argc, argv, process);
  const std::vector<std::string> wanted = {ADCS_NODE_NAME};
#else
  const bool standalone = false;
  const char* process = "adcs_graph";
  ros::init(argc, argv, process);
  std::vector<std::string> wanted(names::kTickNodes.begin(), names::kTickNodes.end());
  ros::NodeHandle("~").getParam("nodes", wanted);
#endif
  // With the monitor among others this process's output is the user's console
  // (mission.launch): the monitor prints the transitions and progress itself, so the nodes'
  // INFO lines (the same transitions again) stay out of it; warnings and errors still show.
  if (wanted.size() > 1 &&
      std::find(wanted.begin(), wanted.end(), names::node::kMissionMonitor) != wanted.end() &&
      ros::console::set_logger_level(ROSCONSOLE_DEFAULT_NAME, ros::console::levels::Warn)) {
    ros::console::notifyLoggerLevelsChanged();
  }
  ros::NodeHandle nh;
  std::vector<std::unique_ptr<NodeBase>> nodes;
  for (const std::string& name : wanted) {
    const auto it = nodeFactories().find(name);
    if (it == nodeFactories().end()) {
      std::string known;
      for (const auto& [n, f] : nodeFactories()) known += (known.empty() ? "" : ", ") + n;
      reportStartupFailure(process, ros::NodeHandle("~").resolveName("nodes") + ": unknown node '" +
                                        name + "' (known: " + known + ")");
      return 1;
    }
    try {
      nodes.push_back(
          it->second(nh, standalone ? ros::NodeHandle("~") : ros::NodeHandle("/" + name)));
    } catch (const std::exception& e) {
      reportStartupFailure(name, e.what());
      return 1;
    }
  }
  ros::spin();  // one thread: every callback of every node, in arrival order
  int status = 0;
  for (const auto& node : nodes) status = status != 0 ? status : node->exitCode();
  nodes.clear();
  return status;
}
