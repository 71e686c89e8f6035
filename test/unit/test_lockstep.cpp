// The ROS-free pieces the nodes hand their decisions to: the truth's Lockstep (start-up,
// command acceptance, hold on timeout, what follows a step, status), the recorder's filters
// and the status reports. The graph plumbing (input gate, tick join, previous-command queue,
// input health) is tested in test_graph_plumbing.
// Expected values follow from the contracts in the headers (no physics here); where a
// number is derived it says how.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/status_report.h"
#include "cubesat_adcs/core/fsw/stages.h"
#include "cubesat_adcs/core/mission/lockstep.h"
#include "cubesat_adcs/core/mission/record_filter.h"
#include "cubesat_adcs/core/plant/stages.h"
#include "cubesat_adcs/graph/input_health.h"

namespace adcs {
namespace {

// The graph's names (names.yaml) as the recorder sees the topics: at the root namespace.
std::string absolute(const char* name) {
  return name[0] == '/' ? std::string(name) : std::string("/") + name;
}
const std::string kState = absolute(names::topic::kTruthState);
const std::string kApplied = absolute(names::topic::kAppliedCommand);
const std::string kAttitude = absolute(names::topic::kAttitude);
const std::string kCommand = absolute(names::topic::kActuatorCommand);
const std::string kGyro = names::node::kGyro;
const std::string kAllocator = names::node::kAllocator;
const std::string kRecorder = names::node::kMissionRecorder;

MissionParams unpaced() {
  MissionParams m;
  m.command_timeout_s = 5.0;
  return m;
}

TEST(Lockstep, StartsOnlyWhenEveryRequiredNodeIsReadyAndTheCommandConnected) {
  Lockstep l({kGyro, kAllocator}, 100, unpaced(), 0.1);
  EXPECT_EQ(l.missing(), kAllocator + " " + kGyro);  // sorted, space-separated
  EXPECT_FALSE(l.canStart(true));
  l.ready(kGyro);
  l.ready("someone_else");  // not required: changes nothing
  EXPECT_EQ(l.missing(), kAllocator);
  l.ready(kAllocator);
  EXPECT_EQ(l.missing(), "");
  EXPECT_FALSE(l.canStart(false));  // nobody publishes the command yet
  EXPECT_TRUE(l.canStart(true));
  EXPECT_FALSE(l.running());
  l.start(10.0);
  EXPECT_TRUE(l.running());
}

TEST(Lockstep, AcceptsOnlyTheCommandOfTheCurrentTickWhileRunning) {
  Lockstep l({}, 100, unpaced(), 0.1);
  EXPECT_NE(l.refuse(0, 0), "");  // not started
  l.start(0.0);
  EXPECT_EQ(l.refuse(7, 7), "");
  EXPECT_NE(l.refuse(6, 7).find("tick 6 while at tick 7"), std::string::npos);
  EXPECT_NE(l.refuse(8, 7), "");
  l.finish(RunState::kComplete, "mission complete");
  EXPECT_TRUE(l.finished());
  EXPECT_NE(l.refuse(7, 7), "");
}

TEST(Lockstep, TheFlightSoftwareIsLostAfterItsTimeoutWithoutACommandHeldTicksIncluded) {
  MissionParams m = unpaced();
  m.fsw_lost_timeout_s = 8.0;
  Lockstep l({}, 100, m, 0.1);
  l.start(0.0);
  EXPECT_FALSE(l.fswLost(100.0));  // no tick out yet
  l.tickStarted(0, 1.0);
  l.commandAccepted(0, 1.5);
  l.stepped();
  l.tickStarted(1, 2.0);  // from here nothing comes: held at 7 s, the next tick out then
  l.holdCommand();
  l.stepped();
  l.tickStarted(2, 7.0);
  EXPECT_FALSE(l.fswLost(9.99));
  EXPECT_TRUE(l.fswLost(10.0));  // 8 s since tick 1 went out
  EXPECT_NE(l.fswLostReason(10.0).find("no actuator command for 8.0 s "
                                       "(mission/fsw_lost_timeout_s 8.0 s; 1 held)"),
            std::string::npos)
      << l.fswLostReason(10.0);
  l.commandAccepted(2, 9.0);  // a command again: found
  l.stepped();
  EXPECT_FALSE(l.fswLost(50.0));
  m.fsw_lost_timeout_s = 0.0;  // never
  Lockstep never({}, 100, m, 0.1);
  never.start(0.0);
  never.tickStarted(0, 0.0);
  EXPECT_FALSE(never.fswLost(1e6));
}

TEST(Lockstep, HoldsOnlyAfterTheTimeoutOfAnAwaitedTick) {
  Lockstep l({}, 100, unpaced(), 0.1);
  l.start(0.0);
  EXPECT_FALSE(l.commandOverdue(100.0));  // no tick out yet
  l.tickStarted(0, 1.0);
  EXPECT_FALSE(l.commandOverdue(5.99));  // 4.99 s < command_timeout_s = 5 s
  EXPECT_TRUE(l.commandOverdue(6.0));
  l.holdCommand();
  l.stepped();
  EXPECT_FALSE(l.commandOverdue(60.0));  // stepped: nothing awaited
  EXPECT_EQ(l.commandsHeld(), 1);
  l.tickStarted(100, 61.0);  // the final state: no command is awaited for it
  EXPECT_FALSE(l.commandOverdue(100.0));
}

TEST(Lockstep, WhatFollowsAStep) {
  Lockstep l({}, 100, unpaced(), 0.1);
  l.start(0.0);
  EXPECT_EQ(l.afterStep(5, true, 0.0), Lockstep::Next::kNow);
  EXPECT_EQ(l.afterStep(100, true, 0.0), Lockstep::Next::kFinalState);
  EXPECT_EQ(l.afterStep(5, false, 0.0), Lockstep::Next::kAbort);  // before completion too
  EXPECT_EQ(l.abortReason(), "the truth state became non-finite at tick 4");
  EXPECT_EQ(l.afterStep(100, false, 0.0), Lockstep::Next::kAbort);
  // Paced at realtime_factor 2 and 0.1 s ticks: tick k is due 0.05 k s after the start.
  MissionParams m = unpaced();
  m.realtime_factor = 2.0;
  m.pacing_jitter_limit_s = 0.001;
  Lockstep p({}, 100, m, 0.1);
  ASSERT_TRUE(p.paced());
  p.start(10.0);
  EXPECT_DOUBLE_EQ(p.due_s(4), 10.2);
  EXPECT_EQ(p.afterStep(4, true, 10.1), Lockstep::Next::kPaced);
  EXPECT_EQ(p.afterStep(4, true, 10.2), Lockstep::Next::kNow);
}

TEST(Lockstep, StatusAndReportCountWhatHappened) {
  Lockstep l({}, 100, unpaced(), 0.1);
  InputHealth commands;
  RunStatus s = l.status(0, 0.0, 3.0, commands);
  EXPECT_EQ(s.state, RunState::kWaiting);
  EXPECT_EQ(s.reason, "waiting for the graph");
  EXPECT_EQ(s.realtime_factor, 0.0);
  EXPECT_FALSE(s.pacing.has_value());
  EXPECT_EQ(l.report(0, 0.0, 3.0, commands).level, StatusReport::Level::kOk);

  l.start(1.0);
  l.tickStarted(0, 1.0);
  l.holdCommand();
  commands.rejected = 2;
  commands.untrusted = 1;
  l.finish(RunState::kComplete, "mission complete");
  // 10 sim-s in 2 wall-s (started at 1 s, now 3 s): 5x.
  s = l.status(100, 10.0, 3.0, commands);
  EXPECT_EQ(s.state, RunState::kComplete);
  EXPECT_EQ(s.ticks_done, 100);
  EXPECT_EQ(s.ticks_total, 100);
  EXPECT_EQ(s.commands_held, 1);
  EXPECT_EQ(s.commands_rejected, 2);
  EXPECT_EQ(s.commands_untrusted, 1);
  EXPECT_DOUBLE_EQ(s.realtime_factor, 5.0);
  const StatusReport r = l.report(100, 10.0, 3.0, commands);
  EXPECT_EQ(r.level, StatusReport::Level::kWarn);
  EXPECT_EQ(r.summary, "late actuator commands held");
  EXPECT_EQ(r.value("late commands"), "1");
  EXPECT_EQ(r.value("rejected commands"), "2");
  EXPECT_EQ(r.value("real-time factor"), "5");
  EXPECT_NE(l.summaryLine(10.0, commands).find("1 commands held after the timeout"),
            std::string::npos);
}

TEST(Lockstep, PacedStatusCarriesTheJitter) {
  MissionParams m = unpaced();
  m.realtime_factor = 1.0;
  m.pacing_jitter_limit_s = 0.001;
  Lockstep l({}, 100, m, 0.1);
  l.start(0.0);
  l.tickStarted(0, 0.0);
  l.tickStarted(1, 0.1 + 0.0005);  // 500 us late: not late by the 1 ms limit
  const RunStatus s = l.status(2, 0.2, 0.2, InputHealth{});
  ASSERT_TRUE(s.pacing.has_value());
  EXPECT_EQ(s.pacing->ticks, 1);
  EXPECT_NEAR(s.pacing->jitter_max_us, 500.0, 10.0);  // the Pacer's bins are about 1 % wide
  EXPECT_EQ(s.pacing->ticks_started_late, 0);
}

TEST(Lockstep, RejectsPacingLimitsOutOfRange) {
  MissionParams m = unpaced();
  m.realtime_factor = 1.0;
  m.pacing_jitter_limit_s = 0.0;  // must be positive when paced
  EXPECT_THROW(Lockstep({}, 100, m, 0.1), std::invalid_argument);
}

// A recorded run (the recorder among the required nodes): the truth runs at most the
// window ahead of the last tick the bag holds and completes only with the final tick in it.
// Window 10 and timeout 30 s are chosen for the arithmetic; the rule is lockstep.h's.
MissionParams recordedParams() {
  MissionParams m = unpaced();
  m.record_window_ticks = 10;
  m.record_timeout_s = 30.0;
  return m;
}
RecordProgress through(long k, RecordState state = RecordState::kRecording) {
  RecordProgress p;
  p.state = state;
  p.through = k;
  if (state == RecordState::kFailed) p.reason = "cannot write the bag /x.bag: disk full";
  return p;
}

TEST(Lockstep, ARecordedRunWaitsAWindowAheadOfTheBag) {
  Lockstep unrecorded({kGyro}, 100, recordedParams(), 0.1, kRecorder);
  EXPECT_FALSE(unrecorded.recorded());  // the recorder is not among the required nodes
  EXPECT_EQ(unrecorded.afterStep(50, true, 0.0), Lockstep::Next::kNow);

  Lockstep l({kGyro, kRecorder}, 100, recordedParams(), 0.1, kRecorder);
  ASSERT_TRUE(l.recorded());
  l.start(0.0);
  // Nothing in the bag yet (through -1): ticks up to -1 + 10 = 9 go, tick 10 waits.
  EXPECT_EQ(l.afterStep(9, true, 1.0), Lockstep::Next::kNow);
  EXPECT_EQ(l.afterStep(10, true, 1.0), Lockstep::Next::kRecorder);
  // Progress that still leaves tick 10 more than a window ahead: it keeps waiting.
  EXPECT_EQ(l.recorderProgress(through(-1), 10, 2.0), Lockstep::Next::kRecorder);
  EXPECT_EQ(l.recorderProgress(through(0), 10, 3.0), Lockstep::Next::kNow);
  EXPECT_EQ(l.recordedThrough(), 0);
  // Not waiting: progress changes nothing (kRecorder: no tick to start).
  EXPECT_EQ(l.recorderProgress(through(5), 11, 3.5), Lockstep::Next::kRecorder);
  EXPECT_EQ(l.afterStep(15, true, 4.0), Lockstep::Next::kNow);
  // The wall time spent waiting: 1 s to 3 s.
  EXPECT_DOUBLE_EQ(l.status(15, 1.5, 4.0, InputHealth{}).record_wait_s, 2.0);
  EXPECT_EQ(l.status(15, 1.5, 4.0, InputHealth{}).ticks_recorded, 6);  // ticks 0..5
  // The end: the final tick (100) is out; the run completes once the bag holds it.
  EXPECT_EQ(l.afterStep(100, true, 5.0), Lockstep::Next::kFinalState);
  EXPECT_FALSE(l.mayComplete(5.0));
  EXPECT_EQ(l.recorderProgress(through(99), 100, 6.0), Lockstep::Next::kRecorder);
  EXPECT_EQ(l.recorderProgress(through(100), 100, 7.0), Lockstep::Next::kComplete);
}

TEST(Lockstep, ARecorderFailureOrSilenceAbortsTheRun) {
  Lockstep l({kRecorder}, 100, recordedParams(), 0.1, kRecorder);
  l.start(0.0);
  EXPECT_EQ(l.recorderProgress(through(4), 5, 1.0), Lockstep::Next::kRecorder);
  // A failure aborts whether or not the truth waits, with the recorder's reason and what
  // the bag holds.
  EXPECT_EQ(l.recorderProgress(through(6, RecordState::kFailed), 8, 2.0), Lockstep::Next::kAbort);
  EXPECT_EQ(l.abortReason(), l.recorderFailure(2.0));
  EXPECT_EQ(l.recorderFailure(2.0),
            "recording failed: cannot write the bag /x.bag: disk full (the bag holds ticks 0 to "
            "6 of 0 to 100)");

  Lockstep quiet({kRecorder}, 100, recordedParams(), 0.1, kRecorder);
  quiet.start(0.0);
  EXPECT_FALSE(quiet.recorderOverdue(1000.0));  // not waiting: no timeout
  EXPECT_EQ(quiet.afterStep(20, true, 10.0), Lockstep::Next::kRecorder);
  EXPECT_FALSE(quiet.recorderOverdue(39.9));  // 29.9 s < record_timeout_s = 30 s
  EXPECT_EQ(quiet.recorderProgress(through(3), 20, 35.0), Lockstep::Next::kRecorder);
  EXPECT_FALSE(quiet.recorderOverdue(64.9));  // progress at 35 s restarts the 30 s
  EXPECT_TRUE(quiet.recorderOverdue(65.0));
  EXPECT_EQ(quiet.recorderFailure(65.0),
            "the recorder wrote nothing for 30.0 s (mission/record_timeout_s; the bag holds ticks "
            "0 to 3 of 0 to 100)");
}

TEST(Lockstep, TheFinalStateTakesNoCommand) {
  Lockstep l({}, 100, unpaced(), 0.1);
  l.start(0.0);
  EXPECT_FALSE(l.ended(99));
  EXPECT_TRUE(l.ended(100));  // a recorded run waits there for the bag, still running
  EXPECT_TRUE(l.running());
}

// The recorder's ledger: ticks 0..k of the state and the commands applied to reach them.
TEST(RecordLedger, ThroughIsTheLastTruthTickWithItsCommandAndNoGap) {
  RecordLedger ledger(kState, kApplied, 6, 2);
  EXPECT_EQ(ledger.progress().through, -1);
  EXPECT_FALSE(ledger.progressDue());  // nothing moved (the recorder announces at start-up)
  ledger.arrived(kState, 0, true);
  EXPECT_EQ(ledger.progress().through, 0);  // tick 0 needs no command
  ledger.arrived(kState, 1, true);
  EXPECT_EQ(ledger.progress().through, 0);  // tick 1's command (applied at tick 0) not in yet
  ledger.arrived(kApplied, 0, true);
  EXPECT_EQ(ledger.progress().through, 1);
  EXPECT_TRUE(ledger.progressDue());  // 1 >= -1 + 2
  EXPECT_FALSE(ledger.progressDue());
  ledger.arrived(kAttitude, 1, false);                   // decimated: received, not written
  ledger.arrived(kAttitude, 4, true);                    // ticks 2, 3 never came
  ledger.arrived(names::topic::kDiagnostics, -1, true);  // not per tick
  ledger.refused(kCommand);
  for (long k = 2; k <= 6; ++k) ledger.arrived(kState, k, true);
  for (long k = 1; k <= 5; ++k) ledger.arrived(kApplied, k, true);
  EXPECT_EQ(ledger.progress().through, 6);
  EXPECT_TRUE(ledger.progressDue());
  const auto& att = ledger.topics().at(kAttitude);
  EXPECT_EQ(att.written, 1);
  EXPECT_EQ(att.received, 2);
  EXPECT_EQ(att.missing, 2);
  EXPECT_EQ(ledger.topics().at(kCommand).untrusted, 1);
  EXPECT_EQ(ledger.written(), 7 + 6 + 1 + 1);
  EXPECT_EQ(ledger.refused(), 1);
  const StatusReport r = ledger.report();
  EXPECT_EQ(r.level, StatusReport::Level::kWarn);
  EXPECT_EQ(r.value("truth ticks in the bag"), "7");
  EXPECT_EQ(r.value("ticks missing (all per-tick topics)"), "2");
}

TEST(RecordLedger, AGapInATruthTopicOrAWriteErrorFailsTheRecording) {
  RecordLedger ledger(kState, kApplied, 100, 10);
  ledger.arrived(kState, 0, true);
  ledger.arrived(kState, 3, true);
  EXPECT_EQ(ledger.progress().state, RecordState::kFailed);
  EXPECT_EQ(ledger.progress().reason, kState + ": ticks 1 to 2 never arrived");
  EXPECT_EQ(ledger.progress().through, -1);  // a gap holds it where the gap is
  EXPECT_TRUE(ledger.progressDue());         // the state changed
  ledger.fail("cannot write the bag /x.bag: disk full");
  EXPECT_EQ(ledger.progress().reason, kState + ": ticks 1 to 2 never arrived");  // the first
  EXPECT_EQ(ledger.report().level, StatusReport::Level::kError);
  ledger.close();  // a failed recording stays failed
  EXPECT_EQ(ledger.progress().state, RecordState::kFailed);
}

TEST(RecordFilter, OneHertzKeepsWholeSecondsOfEveryControlRate) {
  EXPECT_TRUE(onWholeSecond(0, 0.1));
  EXPECT_FALSE(onWholeSecond(5, 0.1));
  EXPECT_TRUE(onWholeSecond(10, 0.1));
  EXPECT_TRUE(onWholeSecond(200, 0.01));  // 100 Hz: every 100th tick
  EXPECT_FALSE(onWholeSecond(150, 0.01));
  EXPECT_TRUE(onWholeSecond(3, 2.0));  // slower than 1 Hz: every tick
}

TEST(RecordFilter, StatusChangeFilterKeepsChangesAndAMinutelyLine) {
  StatusChangeFilter f(60.0);
  const std::string gyro = kGyro + ": inputs";  // diagnostic status names
  const std::string allocator = kAllocator + ": inputs";
  EXPECT_TRUE(f.keep(gyro, 0, "inputs ok", 0.0));
  EXPECT_FALSE(f.keep(gyro, 0, "inputs ok", 30.0));
  EXPECT_TRUE(f.keep(allocator, 0, "inputs ok", 30.0));  // another status
  EXPECT_TRUE(f.keep(gyro, 1, "inputs ok", 31.0));       // level changed
  EXPECT_TRUE(f.keep(gyro, 1, "rejected", 32.0));        // message changed
  EXPECT_FALSE(f.keep(gyro, 1, "rejected", 91.9));
  EXPECT_TRUE(f.keep(gyro, 1, "rejected", 92.0));  // 60 s since the last kept
}

TEST(StatusReportTest, FormatsValuesAsDiagnosticsDo) {
  StatusReport r(StatusReport::Level::kWarn, "x");
  r.add("flag", true).add("count", 3L).add("value", 0.25).add("text", "none");
  EXPECT_EQ(r.value("flag"), "True");
  EXPECT_EQ(r.value("count"), "3");
  EXPECT_EQ(r.value("value"), "0.25");
  EXPECT_EQ(r.value("text"), "none");
  EXPECT_EQ(r.value("absent"), "");
}

TEST(RecordFilter, ProfilesByName) {
  EXPECT_EQ(parseRecordProfile("full"), RecordProfile::kFull);
  EXPECT_EQ(parseRecordProfile("default"), RecordProfile::kDefault);
  EXPECT_EQ(parseRecordProfile("minimal"), RecordProfile::kMinimal);
  EXPECT_THROW(parseRecordProfile("everything"), std::invalid_argument);
}

// The mode stage remembers the latest change for fsw/get_status: the initial mode, then a
// commanded one (SAFE is allowed from every mode: mode_machine.cpp's command table).
TEST(ModeStageTest, RemembersTheLatestChange) {
  ModeStage mode(loadOnboardConfig(loadConfigDirectory(ADCS_CONFIG_DIR)),
                 ActuatorConfig::kWheelsAndJets);
  EXPECT_EQ(mode.lastChange().transition.to, Mode::DETUMBLE_COARSE);
  EXPECT_EQ(mode.lastChange().transition.from, Mode::DETUMBLE_COARSE);
  EXPECT_EQ(mode.lastChange().transition.reason, "initial mode");
  EXPECT_FALSE(mode.lastChange().commanded);
  ASSERT_TRUE(mode.command(Mode::SAFE).accepted);
  EXPECT_EQ(mode.lastChange().transition.to, Mode::SAFE);
  EXPECT_TRUE(mode.lastChange().commanded);
  EXPECT_FALSE(mode.command(Mode::SAFE).transition.has_value());  // already there
  EXPECT_TRUE(mode.lastChange().commanded);
}

TEST(StatusReportTest, StagesReportTheirState) {
  const MapParamSource params = loadConfigDirectory(ADCS_CONFIG_DIR);
  const PlantConfig plant = loadPlantConfig(params);
  const OnboardConfig onboard = loadOnboardConfig(params);
  const AllocatorStage allocator(onboard);
  EXPECT_EQ(allocator.healthReport().level, StatusReport::Level::kOk);
  EXPECT_EQ(allocator.healthReport().value("jets stuck open"), "none");
  EXPECT_EQ(allocator.propellantReport().value("commanded propellant [g]"), "0");
  const ModeStage mode(onboard, ActuatorConfig::kWheelsAndJets);
  EXPECT_EQ(mode.report().summary, "DETUMBLE_COARSE");
  const EstimatorStage estimator(onboard);
  EXPECT_EQ(estimator.report().level, StatusReport::Level::kWarn);  // no fix yet
  StarTrackerStage tracker(plant);
  TruthStage truth(plant);
  tracker.measure(truth.sample());
  const StatusReport st = tracker.report();
  EXPECT_EQ(std::stol(st.value("valid samples")) + std::stol(st.value("blinded samples")), 1);
  FaultSchedule faults;
  EXPECT_EQ(faults.report(0.0).summary, "no active fault");
}

}  // namespace
}  // namespace adcs
