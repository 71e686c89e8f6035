// Real-time pacing of the lockstep (realtime_factor r > 0): when each tick is due on the wall
// clock, how late it started (the tick start jitter) and which actuator commands arrived after
// their paced tick, with the verdict a run's summary carries. ROS-free: the caller passes the
// wall time in (seconds of a steady clock) and does the waiting itself.
#pragma once

#include <string>

#include "cubesat_adcs/core/mission/statistics.h"

namespace adcs {

struct PacingReport {
  long ticks = 0;              ///< tick starts measured (tick 0 is the reference, not counted)
  double jitter_p50_us = 0.0;  ///< tick start after its due wall time [us]
  double jitter_p99_us = 0.0;
  double jitter_max_us = 0.0;
  long ticks_started_late = 0;  ///< started more than the jitter limit after their due time
  long commands_late = 0;       ///< a tick's command arrived after the next tick was due
  bool degraded = false;
  std::string degraded_reason;  ///< empty unless degraded
};

class Pacer {
 public:
  /// control_period_s: one tick of sim time; realtime_factor r > 0 (sim s per wall s);
  /// jitter_limit_s: a later start is late, a p99 above it degrades the run;
  /// late_command_limit: more late commands than this degrade it. Throws
  /// std::invalid_argument naming the argument when one is out of range.
  Pacer(double control_period_s, double realtime_factor, double jitter_limit_s,
        long late_command_limit);

  /// Tick 0 starts at wall_s; tick k is due at wall_s + k * control_period_s / r.
  void start(double wall_s) { start_wall_s_ = wall_s; }
  double due_s(long k) const { return start_wall_s_ + wall_period_s_ * static_cast<double>(k); }
  /// Tick k started (its first output went out) at wall_s.
  void tickStarted(long k, double wall_s);
  /// The command for tick k arrived at wall_s (late when tick k + 1 was already due).
  void commandArrived(long k, double wall_s);
  /// Commands so far that arrived after their paced tick (report().commands_late, without
  /// the quantiles).
  long commandsLate() const { return late_commands_; }
  PacingReport report() const;

 private:
  double wall_period_s_, jitter_limit_s_;
  long late_command_limit_;
  double start_wall_s_ = 0.0;
  StreamingStats jitter_us_;
  long late_ticks_ = 0, late_commands_ = 0;
};

}  // namespace adcs
