#include "cubesat_adcs/core/mission/lockstep.h"

#include <cstdio>

namespace adcs {

Lockstep::Lockstep(const std::vector<std::string>& required, long ticks,
                   const MissionParams& mission, double control_period_s,
                   const std::string& recorder)
    : required_(required.begin(), required.end()),
      ticks_(ticks),
      command_timeout_s_(mission.command_timeout_s),
      fsw_lost_timeout_s_(mission.fsw_lost_timeout_s),
      recorded_(!recorder.empty() && required_.count(recorder) != 0),
      record_window_(mission.record_window_ticks),
      record_timeout_s_(mission.record_timeout_s) {
  if (mission.realtime_factor > 0.0) {
    pacer_.emplace(control_period_s, mission.realtime_factor, mission.pacing_jitter_limit_s,
                   mission.pacing_late_command_limit);
  }
}

std::string Lockstep::missing() const {
  std::string list;
  for (const std::string& name : required_) {
    if (ready_.count(name) == 0) list += (list.empty() ? "" : " ") + name;
  }
  return list;
}

void Lockstep::start(double wall_s) {
  start_wall_s_ = wall_s;
  if (pacer_) pacer_->start(wall_s);
  state_ = RunState::kRunning;
  reason_ = "ticking";
}

void Lockstep::tickStarted(long k, double wall_s) {
  if (pacer_) pacer_->tickStarted(k, wall_s);
  tick_wall_s_ = wall_s;
  awaiting_ = k < ticks_;
  if (awaiting_ && !unanswered_) {
    unanswered_ = true;
    unanswered_since_s_ = wall_s;
  }
}

std::string Lockstep::refuse(long k, long at) const {
  if (running() && k == at) return "";
  return "tick " + std::to_string(k) + " while at tick " + std::to_string(at) +
         " (stale, future or repeated)";
}

void Lockstep::commandAccepted(long k, double wall_s) {
  if (pacer_) pacer_->commandArrived(k, wall_s);
  unanswered_ = false;
}

bool Lockstep::fswLost(double wall_s) const {
  return running() && awaiting_ && unanswered_ && fsw_lost_timeout_s_ > 0.0 &&
         wall_s - unanswered_since_s_ >= fsw_lost_timeout_s_;
}

std::string Lockstep::fswLostReason(double wall_s) const {
  char line[200];
  std::snprintf(line, sizeof(line),
                "the flight software is lost: no actuator command for %.1f s "
                "(mission/fsw_lost_timeout_s %.1f s; %ld held)",
                wall_s - unanswered_since_s_, fsw_lost_timeout_s_, held_);
  return line;
}

bool Lockstep::commandOverdue(double wall_s) const {
  return running() && awaiting_ && wall_s - tick_wall_s_ >= command_timeout_s_;
}

Lockstep::Next Lockstep::afterStep(long next, bool state_finite, double wall_s) {
  if (!state_finite) {
    abort_reason_ = "the truth state became non-finite at tick " + std::to_string(next - 1);
    return Next::kAbort;
  }
  if (next >= ticks_) return Next::kFinalState;
  if (behindRecorder(next)) {
    waitForRecorder(wall_s);
    return Next::kRecorder;
  }
  return dueLater(next, wall_s) ? Next::kPaced : Next::kNow;
}

bool Lockstep::behindRecorder(long next) const {
  if (!recorded_) return false;
  return next >= ticks_ ? recorded_through_ < ticks_ : next - recorded_through_ > record_window_;
}

void Lockstep::waitForRecorder(double wall_s) {
  waiting_for_recorder_ = true;
  record_wait_since_s_ = wall_s;
  record_last_progress_s_ = wall_s;
}

Lockstep::Next Lockstep::recorderProgress(const RecordProgress& p, long next, double wall_s) {
  recorder_ = p;
  if (p.through > recorded_through_) {
    recorded_through_ = p.through;
    record_last_progress_s_ = wall_s;
  }
  if (p.state == RecordState::kFailed) {
    abort_reason_ = recorderFailure(wall_s);
    return Next::kAbort;
  }
  if (!waiting_for_recorder_ || behindRecorder(next)) return Next::kRecorder;
  waiting_for_recorder_ = false;
  record_wait_s_ += wall_s - record_wait_since_s_;
  if (next >= ticks_) return Next::kComplete;
  return dueLater(next, wall_s) ? Next::kPaced : Next::kNow;
}

bool Lockstep::mayComplete(double wall_s) {
  if (!behindRecorder(ticks_)) return true;
  waitForRecorder(wall_s);
  return false;
}

bool Lockstep::recorderOverdue(double wall_s) const {
  return waiting_for_recorder_ && wall_s - record_last_progress_s_ >= record_timeout_s_;
}

std::string Lockstep::recorderFailure(double wall_s) const {
  const std::string holds = "the bag holds ticks 0 to " + std::to_string(recorded_through_) +
                            " of 0 to " + std::to_string(ticks_);
  if (recorder_.state == RecordState::kFailed) {
    return "recording failed: " + recorder_.reason + " (" + holds + ")";
  }
  char waited[64];
  std::snprintf(waited, sizeof(waited), "%.1f", wall_s - record_last_progress_s_);
  return "the recorder wrote nothing for " + std::string(waited) +
         " s (mission/record_timeout_s; " + holds + ")";
}

void Lockstep::finish(RunState state, std::string reason) {
  state_ = state;
  reason_ = std::move(reason);
  awaiting_ = false;
}

double Lockstep::realtimeFactor(double sim_t_s, double wall_s) const {
  const double wall = wall_s - start_wall_s_;
  return state_ != RunState::kWaiting && wall > 0.0 ? sim_t_s / wall : 0.0;
}

RunStatus Lockstep::status(long tick, double sim_t_s, double wall_s,
                           const InputHealth& commands) const {
  RunStatus s;
  s.state = state_;
  s.reason = reason_;
  s.ticks_done = tick;
  s.ticks_total = ticks_;
  s.commands_held = held_;
  s.commands_rejected = commands.rejected;
  s.commands_untrusted = commands.untrusted;
  s.commands_late = commandsLate();
  s.realtime_factor = realtimeFactor(sim_t_s, wall_s);
  s.recorded = recorded_;
  s.ticks_recorded = recorded_through_ + 1;
  s.record_wait_s = record_wait_s_ + (waiting_for_recorder_ ? wall_s - record_wait_since_s_ : 0.0);
  if (pacer_) s.pacing = pacer_->report();
  return s;
}

StatusReport Lockstep::report(long tick, double sim_t_s, double wall_s,
                              const InputHealth& commands) const {
  const bool ok =
      held_ == 0 && commands.rejected == 0 && commandsLate() == 0 && commands.untrusted == 0;
  StatusReport r(ok ? StatusReport::Level::kOk : StatusReport::Level::kWarn,
                 held_ == 0 ? "lockstep" : "late actuator commands held");
  r.add("tick", tick)
      .add("sim time [s]", sim_t_s)
      .add("late commands", held_)
      .add("commands after their paced tick", commandsLate())
      .add("rejected commands", commands.rejected)
      .add("untrusted commands", commands.untrusted)
      .add("real-time factor", realtimeFactor(sim_t_s, wall_s));
  if (recorded_) {
    r.add("truth ticks in the bag", recorded_through_ + 1)
        .add("wall time waiting for the recorder [s]",
             record_wait_s_ + (waiting_for_recorder_ ? wall_s - record_wait_since_s_ : 0.0));
  }
  if (pacer_) {
    const PacingReport p = pacer_->report();
    r.add("tick start jitter p50 [us]", p.jitter_p50_us)
        .add("tick start jitter p99 [us]", p.jitter_p99_us)
        .add("tick start jitter max [us]", p.jitter_max_us)
        .add("ticks started late", p.ticks_started_late);
  }
  return r;
}

std::string Lockstep::summaryLine(double sim_t_s, const InputHealth& commands) const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "%s at t = %.1f s (%ld commands held after the timeout, %ld after their paced "
                "tick, %ld rejected, %ld from untrusted publishers)",
                reason_.c_str(), sim_t_s, held_, commandsLate(), commands.rejected,
                commands.untrusted);
  return line;
}

}  // namespace adcs
