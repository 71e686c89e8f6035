#include "cubesat_adcs/core/mission/pacing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace adcs {

namespace {
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("Pacer: ") + what);
}
}  // namespace

Pacer::Pacer(double control_period_s, double realtime_factor, double jitter_limit_s,
             long late_command_limit)
    : wall_period_s_(control_period_s / realtime_factor),
      jitter_limit_s_(jitter_limit_s),
      late_command_limit_(late_command_limit),
      // 1 ns .. 10 s in 2000 logarithmic bins: about 1 % resolution.
      jitter_us_(1e-3, 1e7, 2000) {
  require(std::isfinite(control_period_s) && control_period_s > 0.0,
          "control_period_s must be positive");
  require(std::isfinite(realtime_factor) && realtime_factor > 0.0,
          "realtime_factor must be positive");
  require(std::isfinite(jitter_limit_s) && jitter_limit_s > 0.0, "jitter_limit_s must be positive");
  require(late_command_limit >= 0, "late_command_limit must not be negative");
}

void Pacer::tickStarted(long k, double wall_s) {
  if (k <= 0) return;  // tick 0 defines the start
  const double late_s = std::max(0.0, wall_s - due_s(k));
  jitter_us_.add(late_s * 1e6);
  if (late_s > jitter_limit_s_) ++late_ticks_;
}

void Pacer::commandArrived(long k, double wall_s) {
  if (wall_s > due_s(k + 1)) ++late_commands_;
}

PacingReport Pacer::report() const {
  PacingReport r;
  r.ticks = jitter_us_.count();
  r.ticks_started_late = late_ticks_;
  r.commands_late = late_commands_;
  if (r.ticks > 0) {
    r.jitter_p50_us = jitter_us_.quantile(0.5);
    r.jitter_p99_us = jitter_us_.quantile(0.99);
    r.jitter_max_us = jitter_us_.max();
  }
  char why[200] = "";
  if (r.jitter_p99_us > jitter_limit_s_ * 1e6) {
    std::snprintf(why, sizeof(why), "tick start jitter p99 %.0f us above %.0f us", r.jitter_p99_us,
                  jitter_limit_s_ * 1e6);
  } else if (late_commands_ > late_command_limit_) {
    std::snprintf(why, sizeof(why), "%ld commands after their paced tick (limit %ld)",
                  late_commands_, late_command_limit_);
  }
  r.degraded = why[0] != '\0';
  r.degraded_reason = why;
  return r;
}

}  // namespace adcs
