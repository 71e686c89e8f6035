// Real-time pacing bookkeeping (core/mission/pacing.h). Expected numbers are worked by hand
// from the definitions in pacing.h: tick k due at start + k * dt / r.
#include <gtest/gtest.h>

#include <stdexcept>

#include "cubesat_adcs/core/mission/pacing.h"

namespace adcs {

TEST(Pacer, DueTimesFollowTheRealtimeFactor) {
  Pacer p(0.1, 10.0, 200e-6, 0);  // 0.1 s ticks at 10x: one tick per 10 ms of wall time
  p.start(100.0);
  EXPECT_DOUBLE_EQ(p.due_s(0), 100.0);
  EXPECT_NEAR(p.due_s(1), 100.01, 1e-12);
  EXPECT_NEAR(p.due_s(250), 102.5, 1e-12);
}

TEST(Pacer, JitterQuantilesAndLateTicks) {
  Pacer p(0.01, 1.0, 200e-6, 0);  // 100 Hz, limit 200 us
  p.start(0.0);
  p.tickStarted(0, 0.5);  // tick 0 is the reference: not counted
  // 98 ticks 50 us late, one 300 us late, one early (counts as 0 us late).
  for (long k = 1; k <= 98; ++k) p.tickStarted(k, p.due_s(k) + 50e-6);
  p.tickStarted(99, p.due_s(99) + 300e-6);
  p.tickStarted(100, p.due_s(100) - 1e-3);
  const PacingReport r = p.report();
  EXPECT_EQ(r.ticks, 100);
  EXPECT_EQ(r.ticks_started_late, 1);
  // StreamingStats returns the upper edge of a ~1 % bin.
  EXPECT_NEAR(r.jitter_p50_us, 50.0, 1.0);
  EXPECT_NEAR(r.jitter_p99_us, 50.0, 1.0);  // the 99th of 100 values is still a 50 us one
  EXPECT_NEAR(r.jitter_max_us, 300.0, 1e-6);
  EXPECT_FALSE(r.degraded) << r.degraded_reason;
}

TEST(Pacer, HighP99DegradesTheRun) {
  Pacer p(0.1, 1.0, 200e-6, 0);
  p.start(0.0);
  for (long k = 1; k <= 10; ++k) p.tickStarted(k, p.due_s(k) + (k <= 8 ? 10e-6 : 500e-6));
  const PacingReport r = p.report();
  EXPECT_NEAR(r.jitter_p99_us, 500.0, 6.0);
  EXPECT_TRUE(r.degraded);
  EXPECT_NE(r.degraded_reason.find("p99"), std::string::npos) << r.degraded_reason;
}

TEST(Pacer, CommandAfterItsPacedTickIsLate) {
  Pacer p(0.1, 1.0, 200e-6, 1);  // one late command tolerated
  p.start(0.0);
  p.commandArrived(0, 0.0999);  // before tick 1 is due: on time
  p.commandArrived(1, 0.2001);  // after tick 2 was due
  EXPECT_EQ(p.report().commands_late, 1);
  EXPECT_FALSE(p.report().degraded);
  p.commandArrived(2, 0.35);
  EXPECT_EQ(p.report().commands_late, 2);
  EXPECT_TRUE(p.report().degraded);
  EXPECT_NE(p.report().degraded_reason.find("2 commands"), std::string::npos);
}

TEST(Pacer, RejectsArgumentsByName) {
  EXPECT_THROW(Pacer(0.0, 1.0, 1e-4, 0), std::invalid_argument);
  EXPECT_THROW(Pacer(0.1, 0.0, 1e-4, 0), std::invalid_argument);
  EXPECT_THROW(Pacer(0.1, 1.0, -1.0, 0), std::invalid_argument);
  EXPECT_THROW(Pacer(0.1, 1.0, 1e-4, -1), std::invalid_argument);
  try {
    Pacer(0.1, 0.0, 1e-4, 0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("realtime_factor"), std::string::npos);
  }
}

}  // namespace adcs
