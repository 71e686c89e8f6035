// Joins the inputs of each tick k with the command of tick k-1 when they arrive separately
// (graph plumbing, ROS-free). The estimator node queues its joined sensor samples here and
// pairs each tick with the torque the actuators delivered over the tick before, as the
// headless runner passes it.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

namespace adcs {

/// Orders inputs that need the previous tick's command: each tick's inputs wait for the
/// command of the tick before. After wait_ticks ticks of inputs are held, the oldest goes on
/// with the last command used (a dead commander must not stop the consumer); the first tick
/// never waits, and a tick before any command goes on with `initial`.
template <class Inputs, class Command>
class PreviousCommandQueue {
 public:
  /// One tick ready for its consumer: its inputs and the command of the tick before.
  struct Ready {
    long tick = 0;
    Inputs inputs;
    Command previous_command;
    /// previous_command is tick k-1's (false: an older one, or `initial`, went on).
    bool previous_is_last_tick = false;
  };

  /// Throws std::invalid_argument when wait_ticks is negative.
  PreviousCommandQueue(int wait_ticks, Command initial)
      : wait_ticks_(wait_ticks), last_command_(std::move(initial)) {
    if (wait_ticks < 0) throw std::invalid_argument("wait_ticks: must not be negative");
  }
  void addInputs(long k, Inputs inputs) { pending_.emplace(k, std::move(inputs)); }
  void addCommand(long k, Command command) { delivered_[k] = std::move(command); }

  /// The next tick ready for the consumer (in tick order), or none yet. `last_tick` is the
  /// consumer's last tick (-1 before the first).
  std::optional<Ready> next(long last_tick) {
    while (!delivered_.empty() && delivered_.begin()->first < last_tick) {
      delivered_.erase(delivered_.begin());
    }
    if (pending_.empty()) return std::nullopt;
    const long k = pending_.begin()->first;
    const auto it = delivered_.find(k - 1);
    const bool fresh = it != delivered_.end();
    if (fresh) {
      last_command_ = it->second;
    } else if (last_tick >= 0 && static_cast<long>(pending_.size()) <= wait_ticks_) {
      return std::nullopt;  // the previous tick's command is still on its way
    }
    Ready ready{k, std::move(pending_.begin()->second), last_command_, fresh};
    pending_.erase(pending_.begin());
    return ready;
  }

 private:
  int wait_ticks_;
  std::map<long, Inputs> pending_;     ///< the inputs of each tick not yet handed on
  std::map<long, Command> delivered_;  ///< the command of each tick
  Command last_command_;               ///< the command paired with the latest tick handed on
};

}  // namespace adcs
