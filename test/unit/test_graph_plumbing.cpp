// The graph plumbing (adcs_graph_plumbing, ROS-free): the input gate of each gated input,
// the exact-tick join, the queue pairing each tick with the previous tick's command (the
// estimator node's) and the input health with its stale-input watchdog. Expected values
// follow from the contracts in the headers (no physics here); where a number is derived it
// says how.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/types.h"
#include "cubesat_adcs/graph/input_health.h"
#include "cubesat_adcs/graph/previous_command_queue.h"
#include "cubesat_adcs/graph/tick_gate.h"
#include "cubesat_adcs/graph/tick_join.h"

namespace adcs {
namespace {

/// Inputs of tick k are 10 k, so a test sees which tick's inputs travel; commands are torques.
using Queue = PreviousCommandQueue<long, Vec3>;

TEST(TickGate, AcceptsOnlyNewerTicksWithinTheLead) {
  TickGate g;
  EXPECT_NO_THROW(g.check(0));
  g.accepted(5);
  EXPECT_THROW(g.check(5), std::invalid_argument);  // repeated
  EXPECT_THROW(g.check(4), std::invalid_argument);  // stale
  EXPECT_NO_THROW(g.check(6));
  EXPECT_NO_THROW(g.check(5 + TickGate::kMaxLead));
  try {
    g.check(6 + TickGate::kMaxLead);
    ADD_FAILURE() << "a tick beyond the lead passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("header.stamp"), std::string::npos) << e.what();
  }
}

TEST(TickJoin, CallsBackOnCompleteTicksAndDropsOlderIncompleteOnes) {
  std::vector<long> fired;
  TickJoin<int, double> join([&](long k, const int& a, const double& b) {
    EXPECT_EQ(a, static_cast<int>(k));
    EXPECT_EQ(b, 0.5 * static_cast<double>(k));
    fired.push_back(k);
  });
  join.add<0>(1, 1);
  join.add<0>(2, 2);
  join.add<1>(2, 1.0);  // tick 2 complete: fires, and the incomplete tick 1 goes
  join.add<1>(1, 0.5);  // too late for tick 1: never fires
  join.add<1>(3, 1.5);
  join.add<0>(3, 3);
  EXPECT_EQ(fired, (std::vector<long>{2, 3}));
}

TEST(TickJoin, KeepsAtMostMaxPendingTicks) {
  int fired = 0;
  TickJoin<int, int> join([&](long, const int&, const int&) { ++fired; }, 3);
  for (long k = 0; k < 10; ++k) join.add<0>(k, 0);
  join.add<1>(0, 0);  // tick 0 was dropped (only 7, 8, 9 are kept)
  EXPECT_EQ(fired, 0);
  join.add<1>(9, 0);
  EXPECT_EQ(fired, 1);
}

TEST(PreviousCommandQueue, PairsEachTickWithThePreviousTicksCommand) {
  Queue q(2, Vec3::Zero());
  q.addInputs(0, 10L * 0);
  auto in = q.next(-1);  // the first tick never waits
  ASSERT_TRUE(in.has_value());
  EXPECT_EQ(in->tick, 0);
  EXPECT_EQ(in->previous_command, Vec3::Zero());
  q.addInputs(1, 10L * 1);
  EXPECT_FALSE(q.next(0).has_value());  // waits for tick 0's command
  q.addCommand(0, Vec3(1, 2, 3));
  in = q.next(0);
  ASSERT_TRUE(in.has_value());
  EXPECT_EQ(in->tick, 1);
  EXPECT_EQ(in->inputs, 10);  // tick 1's own inputs
  EXPECT_EQ(in->previous_command, Vec3(1, 2, 3));
  EXPECT_FALSE(q.next(1).has_value());  // nothing pending
}

TEST(PreviousCommandQueue, GoesOnWithTheLastCommandAfterWaitTicks) {
  Queue q(2, Vec3::Zero());
  q.addInputs(0, 10L * 0);
  q.addCommand(0, Vec3(1, 0, 0));
  ASSERT_TRUE(q.next(-1).has_value());
  ASSERT_TRUE((q.addInputs(1, 10L * 1), q.next(0)).has_value());  // with tick 0's command
  q.addInputs(2, 10L * 2);  // tick 1's command never comes (a dead allocator)
  EXPECT_FALSE(q.next(1).has_value());
  q.addInputs(3, 10L * 3);
  EXPECT_FALSE(q.next(1).has_value());  // 2 held: still within wait_ticks
  q.addInputs(4, 10L * 4);              // 3 held: tick 2 goes on with the last torque
  const auto in = q.next(1);
  ASSERT_TRUE(in.has_value());
  EXPECT_EQ(in->tick, 2);
  EXPECT_EQ(in->previous_command, Vec3(1, 0, 0));
  EXPECT_THROW(Queue(-1, Vec3::Zero()), std::invalid_argument);
}

TEST(InputHealth, Levels) {
  InputHealth h;
  EXPECT_EQ(h.report().level, StatusReport::Level::kOk);
  h.rejected = 1;
  EXPECT_EQ(h.report().level, StatusReport::Level::kWarn);
  EXPECT_EQ(h.report().summary, "rejected malformed input messages");
  h.untrusted = 1;
  EXPECT_EQ(h.report().summary, "ignored messages from untrusted publishers");
  h.stale = true;
  h.stale_for_s = 4.04;
  EXPECT_EQ(h.report().level, StatusReport::Level::kError);
  EXPECT_EQ(h.report().summary, "inputs stale: nothing received for 4.0 s (wall clock)");
}

// The watchdog's verdicts over one outage (stale_after 3 s): quiet before the first input,
// stale once more than 3 s passed, back with the next input.
TEST(InputHealth, WatchdogAndCounts) {
  InputHealth h;
  using W = InputHealth::Watch;
  EXPECT_EQ(h.watch(100.0, 3.0), W::kQuiet);
  h.last_input_wall_s = 100.0;
  EXPECT_EQ(h.watch(102.0, 3.0), W::kFresh);
  EXPECT_EQ(h.watch(103.5, 3.0), W::kBecameStale);
  EXPECT_TRUE(h.stale);
  EXPECT_DOUBLE_EQ(h.stale_for_s, 3.5);
  EXPECT_EQ(h.watch(110.0, 3.0), W::kStillStale);
  h.last_input_wall_s = 110.5;
  EXPECT_EQ(h.watch(111.0, 3.0), W::kBack);
  EXPECT_FALSE(h.stale);
  // (The input names are labels here: any text would do.)
  EXPECT_EQ(h.countRejected("gyro input", "angular_velocity.x: non-finite"),
            "gyro input: angular_velocity.x: non-finite");
  h.countUntrusted("truth input", "/intruder");
  EXPECT_EQ(h.rejected, 1);
  EXPECT_EQ(h.untrusted, 1);
  EXPECT_EQ(h.last_untrusted, "/intruder on truth input");
}

}  // namespace
}  // namespace adcs
