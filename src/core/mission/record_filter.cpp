#include "cubesat_adcs/core/mission/record_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace adcs {

RecordProfile parseRecordProfile(const std::string& name) {
  if (name == "full") return RecordProfile::kFull;
  if (name == "default") return RecordProfile::kDefault;
  if (name == "minimal") return RecordProfile::kMinimal;
  throw std::invalid_argument("must be full, default or minimal, got '" + name + "'");
}

bool onWholeSecond(long tick, double dt_s) {
  const long per_second = std::max(1L, std::lround(1.0 / dt_s));
  return tick % per_second == 0;
}

bool StatusChangeFilter::keep(const std::string& name, int level, const std::string& message,
                              double t_s) {
  Last& last = last_[name];
  if (last.level == level && last.message == message && t_s - last.t_s < period_s_) return false;
  last.level = level;
  last.message = message;
  last.t_s = t_s;
  return true;
}

RecordLedger::RecordLedger(std::string state_topic, std::string applied_topic, long final_tick,
                           long ack_every)
    : state_topic_(std::move(state_topic)),
      applied_topic_(std::move(applied_topic)),
      final_tick_(final_tick),
      ack_every_(std::max(1L, ack_every)) {
  topics_[state_topic_];
  topics_[applied_topic_];
}

void RecordLedger::arrived(const std::string& topic, long k, bool kept) {
  Topic& t = topics_[topic];
  if (kept) ++t.written;
  if (k < 0) return;
  ++t.received;
  if (t.last >= 0 && k > t.last + 1) {
    t.missing += k - t.last - 1;
    if (topic == state_topic_ || topic == applied_topic_) {
      fail(topic + ": ticks " + std::to_string(t.last + 1) + " to " + std::to_string(k - 1) +
           " never arrived");
    }
  }
  if (t.first < 0) t.first = k;
  t.last = std::max(t.last, k);
}

void RecordLedger::fail(std::string reason) {
  if (state_ == RecordState::kFailed) return;  // the first failure is the reason
  state_ = RecordState::kFailed;
  reason_ = std::move(reason);
}

RecordProgress RecordLedger::progress() const {
  RecordProgress p;
  p.state = state_;
  p.reason = reason_;
  // The state of tick k and the command that led to it (applied at tick k - 1), both without
  // a gap from tick 0: a truth topic with a missing tick holds `through` where the gap is.
  const Topic& s = topics_.at(state_topic_);
  const Topic& a = topics_.at(applied_topic_);
  const long state_through = s.first == 0 && s.missing == 0 ? s.last : -1;
  const long applied_through = a.first == 0 && a.missing == 0 ? a.last + 1 : 0;
  p.through = std::min(state_through, applied_through);
  return p;
}

bool RecordLedger::progressDue() {
  const long through = progress().through;
  const bool due = state_ != published_state_ || through >= published_through_ + ack_every_ ||
                   (through >= final_tick_ && published_through_ < final_tick_);
  if (due) {
    published_state_ = state_;
    published_through_ = through;
  }
  return due;
}

long RecordLedger::written() const {
  long n = 0;
  for (const auto& [name, t] : topics_) n += t.written;
  return n;
}

long RecordLedger::refused() const {
  long n = 0;
  for (const auto& [name, t] : topics_) n += t.untrusted;
  return n;
}

StatusReport RecordLedger::report() const {
  long missing = 0;
  for (const auto& [name, t] : topics_) missing += t.missing;
  const RecordProgress p = progress();
  StatusReport r;
  if (state_ == RecordState::kFailed) {
    r = StatusReport(StatusReport::Level::kError, "recording failed: " + reason_);
  } else if (refused() > 0 || missing > 0) {
    r = StatusReport(StatusReport::Level::kWarn, "messages refused or ticks missing");
  } else {
    r = StatusReport(StatusReport::Level::kOk, "recording");
  }
  r.add("truth ticks in the bag", p.through + 1)
      .add("final tick", final_tick_)
      .add("messages written", written())
      .add("messages refused (untrusted publisher)", refused())
      .add("ticks missing (all per-tick topics)", missing);
  return r;
}

}  // namespace adcs
