// The per-input tick gate of the node base, without ROS (graph plumbing,
// adcs_graph_plumbing).
#pragma once

namespace adcs {

/// Gates one input's ticks: each accepted tick is newer than the last accepted one and at
/// most kMaxLead after it (the reference is the input's own last tick, not a node's clock:
/// under load a node's sim clock can lag the data by tens of ticks).
class TickGate {
 public:
  static constexpr long kMaxLead = 1000;
  /// Throws std::invalid_argument naming header.stamp when tick k may not be accepted.
  void check(long k) const;
  void accepted(long k) { last_ = k; }

 private:
  long last_ = -1;
};

}  // namespace adcs
