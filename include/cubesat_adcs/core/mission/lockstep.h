// The truth's side of the lockstep graph, without ROS: which nodes it waits for before the
// first tick, whether an actuator command may be applied, when a missing command is held,
// and what the run's status and diagnostics say. truth_dynamics passes wall times in
// (seconds of a steady clock), does the publishing and owns the threads; every decision is
// here, tested in test_lockstep.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/status_report.h"
#include "cubesat_adcs/core/mission/pacing.h"
#include "cubesat_adcs/core/mission/record_filter.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/graph/input_health.h"

namespace adcs {

/// The state of a run (the values of MissionStatus' constants; the bridge checks them).
enum class RunState { kWaiting = 0, kRunning = 1, kComplete = 2, kAborted = 3 };

/// A run's status (sim/mission_status in core terms).
struct RunStatus {
  RunState state = RunState::kWaiting;
  std::string reason;
  long ticks_done = 0, ticks_total = 0;
  long commands_held = 0;              ///< ticks whose command missed the timeout (last one held)
  long commands_rejected = 0;          ///< malformed, off-grid, stale or repeated
  long commands_untrusted = 0;         ///< from a publisher other than the configured one
  long commands_late = 0;              ///< paced runs: arrived after their paced tick
  double realtime_factor = 0.0;        ///< sim s per wall s since the start (0 while waiting)
  bool recorded = false;               ///< the mission recorder takes part in the lockstep
  long ticks_recorded = 0;             ///< recorded runs: truth ticks the bag holds (0..through)
  double record_wait_s = 0.0;          ///< recorded runs: wall time the truth waited for the bag
  std::optional<PacingReport> pacing;  ///< paced runs only
};

class Lockstep {
 public:
  /// `required`: the nodes that must announce themselves ready; `ticks`: the run's length of
  /// control_period_s [s] each. A realtime_factor > 0 in `mission` makes the run paced (Pacer).
  /// Throws std::invalid_argument naming the parameter when the pacing limits are out of range.
  /// With `recorder` among the required nodes the run is recorded: the truth runs at most
  /// mission.record_window_ticks ahead of the last tick the bag holds, and the run is complete
  /// only once the bag holds the final tick.
  Lockstep(const std::vector<std::string>& required, long ticks, const MissionParams& mission,
           double control_period_s, const std::string& recorder = "");

  // ---- start-up
  void ready(const std::string& node) { ready_.insert(node); }
  /// The required nodes not yet ready, space-separated ("" when none).
  std::string missing() const;
  /// True when every required node is ready and the command has a publisher.
  bool canStart(bool command_connected) const { return command_connected && missing().empty(); }
  void start(double wall_s);

  // ---- ticks
  /// Tick k went out at wall_s (its first output); a command is then awaited unless k is the
  /// final state.
  void tickStarted(long k, double wall_s);
  /// Why a command for tick k cannot be applied while the truth is at tick `at` ("": it can).
  std::string refuse(long k, long at) const;
  /// The command for tick k was accepted at wall_s.
  void commandAccepted(long k, double wall_s);
  /// True when a tick is out and its command has not come within the timeout: the caller
  /// then holds the last command (holdCommand) and steps with it.
  bool commandOverdue(double wall_s) const;
  void holdCommand() { ++held_; }
  /// True when no command has been accepted for mission.fsw_lost_timeout_s since a tick
  /// went out (held ticks go on counting): the caller aborts with fswLostReason.
  bool fswLost(double wall_s) const;
  std::string fswLostReason(double wall_s) const;
  /// The truth stepped: no command is awaited until the next tick starts.
  void stepped() { awaiting_ = false; }
  /// What follows a step to tick `next`: kAbort when the new state is not finite (nothing
  /// sensible can follow; abortReason says so), kFinalState after the run's last tick (publish
  /// it, then complete when mayComplete), kRecorder when a recorded run is a window ahead of
  /// the bag (the tick waits: recorderProgress then says when it may go), kPaced when a paced
  /// run must wait for the tick's wall time, else kNow. kComplete: the run is complete.
  enum class Next { kAbort, kFinalState, kComplete, kPaced, kNow, kRecorder };
  Next afterStep(long next, bool state_finite, double wall_s);
  /// Why the run aborts after a kAbort.
  const std::string& abortReason() const { return abort_reason_; }
  /// Paced runs: the wall time tick k is due (0 for an unpaced run).
  double due_s(long k) const { return pacer_ ? pacer_->due_s(k) : 0.0; }
  bool paced() const { return pacer_.has_value(); }
  void finish(RunState state, std::string reason);

  // ---- recording
  bool recorded() const { return recorded_; }
  /// The recorder's progress arrived at wall_s. While the truth waits for the bag, says what
  /// follows for tick `next` now: kAbort when the recorder failed (abortReason says why),
  /// kRecorder to wait on, kComplete when the bag holds the final tick, else kPaced or kNow.
  /// Not waiting: kAbort on a failure, else kRecorder (nothing to do).
  Next recorderProgress(const RecordProgress& p, long next, double wall_s);
  /// The run ended its last tick; true when it may complete now, false when it waits for the
  /// bag to hold the final tick (recorderProgress then says kComplete).
  bool mayComplete(double wall_s);
  /// True when the truth has waited for the recorder longer than mission.record_timeout_s.
  bool recorderOverdue(double wall_s) const;
  /// Why the run ends on the recorder's account (a failure or the timeout), naming the tick.
  std::string recorderFailure(double wall_s) const;
  long recordedThrough() const { return recorded_through_; }

  bool running() const { return state_ == RunState::kRunning; }
  /// True once no command can be applied any more: finished, or at the final state `at`
  /// (a recorded run waits there for the bag).
  bool ended(long at) const { return finished() || at >= ticks_; }
  bool finished() const { return state_ == RunState::kComplete || state_ == RunState::kAborted; }
  bool aborted() const { return state_ == RunState::kAborted; }
  long commandsHeld() const { return held_; }
  long commandsLate() const { return pacer_ ? pacer_->commandsLate() : 0; }

  // ---- reporting; sim_t_s and tick are the truth's, wall_s now, `commands` what the
  // truth's input gate counted of the actuator commands
  RunStatus status(long tick, double sim_t_s, double wall_s, const InputHealth& commands) const;
  /// The "lockstep" diagnostic: OK while no command was held, rejected, late or untrusted.
  StatusReport report(long tick, double sim_t_s, double wall_s, const InputHealth& commands) const;
  /// One line for the log at the end of a run.
  std::string summaryLine(double sim_t_s, const InputHealth& commands) const;

 private:
  double realtimeFactor(double sim_t_s, double wall_s) const;
  bool dueLater(long k, double wall_s) const { return pacer_ && wall_s < pacer_->due_s(k); }
  /// True when tick `next` may not start yet: a window ahead of the bag (or, past the last
  /// tick, the bag lacks the final one).
  bool behindRecorder(long next) const;
  void waitForRecorder(double wall_s);

  std::set<std::string> required_, ready_;
  long ticks_;
  double command_timeout_s_;
  std::optional<Pacer> pacer_;
  RunState state_ = RunState::kWaiting;
  std::string reason_ = "waiting for the graph";
  std::string abort_reason_;
  bool awaiting_ = false;  ///< a tick is out and its command not yet in
  double fsw_lost_timeout_s_;
  bool unanswered_ = false;        ///< ticks went out since the last accepted command
  double unanswered_since_s_ = 0;  ///< when the first of them went out
  double tick_wall_s_ = 0.0, start_wall_s_ = 0.0;
  long held_ = 0;
  bool recorded_ = false;
  long record_window_;
  double record_timeout_s_;
  long recorded_through_ = -1;
  RecordProgress recorder_;
  bool waiting_for_recorder_ = false;
  double record_wait_since_s_ = 0.0, record_last_progress_s_ = 0.0, record_wait_s_ = 0.0;
};

}  // namespace adcs
