// What the mission recorder keeps, without ROS: the bag profiles and their rates, the ticks
// of a 1 Hz (sim time) series and the diagnostic statuses worth a line in the bag.
// test_lockstep checks them; which topic a profile records at which rate is the bridge's
// recordPlan (it knows the names).
#pragma once

#include <map>
#include <string>

#include "cubesat_adcs/core/common/status_report.h"

namespace adcs {

/// What goes into a bag (README "Bags"): every topic at every tick, the default selection,
/// or only what the analysis cannot do without.
enum class RecordProfile { kFull, kDefault, kMinimal };
/// "full", "default" or "minimal"; otherwise throws std::invalid_argument saying so.
RecordProfile parseRecordProfile(const std::string& name);

/// How a topic is recorded: every message, one per second of sim time (onWholeSecond), a
/// status when it changes (StatusChangeFilter), or not at all.
enum class RecordRate { kEvery, kOneHertz, kOnChange, kNever };

/// True on the ticks a 1 Hz decimation keeps: every round(1 / dt_s)-th, starting at 0.
bool onWholeSecond(long tick, double dt_s);

/// Keeps a status when its level or message changed since the last kept one of that name,
/// else once per `period_s` of sim time.
class StatusChangeFilter {
 public:
  explicit StatusChangeFilter(double period_s = 60.0) : period_s_(period_s) {}
  /// Call for each status of an array; true when this one is to be kept (and remembers it).
  bool keep(const std::string& name, int level, const std::string& message, double t_s);

 private:
  struct Last {
    int level = -1;
    std::string message;
    double t_s = -1e300;
  };
  double period_s_;
  std::map<std::string, Last> last_;
};

/// What the recorder reports on adcs/recorder_status (the values of RecorderStatus'
/// constants; the bridge checks them).
enum class RecordState { kRecording = 0, kFailed = 1, kClosed = 2 };

/// The recorder's progress in core terms: the truth's Lockstep waits for it.
struct RecordProgress {
  RecordState state = RecordState::kRecording;
  /// Every truth tick up to this one is in the bag: its state (sim/state) and the command
  /// applied to reach it (sim/applied_command); -1 before the first.
  long through = -1;
  std::string reason;  ///< kFailed: why, naming the bag
};

/// The recorder's account of the bag, without ROS: per topic the messages written, those
/// refused (not from the topic's configured publisher) and the ticks that never arrived,
/// and how far the truth's ticks are written (RecordProgress::through).
class RecordLedger {
 public:
  struct Topic {
    long written = 0;
    long untrusted = 0;  ///< refused: from a publisher other than the configured one
    long received = 0;   ///< per-tick messages that arrived (written or decimated)
    long missing = 0;    ///< ticks skipped between two that arrived (never published or lost)
    long first = -1, last = -1;  ///< first and last tick that arrived (-1: none)
  };
  /// `state_topic` and `applied_topic` carry the truth's ticks; `final_tick` is the run's
  /// last; progress is worth publishing every `ack_every` ticks of it (and at the end).
  RecordLedger(std::string state_topic, std::string applied_topic, long final_tick, long ack_every);

  /// A per-tick message of `topic` for tick k arrived from its configured publisher
  /// (tick < 0: not a per-tick message); `kept` when it went into the bag.
  void arrived(const std::string& topic, long k, bool kept);
  /// A message of `topic` from another publisher was refused.
  void refused(const std::string& topic) { ++topics_[topic].untrusted; }
  /// Writing failed: nothing more goes into the bag.
  void fail(std::string reason);
  void close() {
    if (state_ == RecordState::kRecording) state_ = RecordState::kClosed;
  }

  /// True when the progress should be published now: `through` moved ack_every ticks since
  /// the last publication, or reached the final tick, or the state changed. Marks it
  /// published.
  bool progressDue();
  RecordProgress progress() const;
  const std::map<std::string, Topic>& topics() const { return topics_; }
  long written() const;
  long refused() const;
  /// The recorder's diagnostic: ERROR once failed, WARN when messages were refused or
  /// per-tick topics have missing ticks, else OK.
  StatusReport report() const;

 private:
  std::string state_topic_, applied_topic_;
  long final_tick_, ack_every_;
  std::map<std::string, Topic> topics_;
  RecordState state_ = RecordState::kRecording, published_state_ = RecordState::kRecording;
  std::string reason_;
  long published_through_ = -1;
};

}  // namespace adcs
