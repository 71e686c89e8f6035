#include "cubesat_adcs/bridge/record_plan.h"

#include "cubesat_adcs/bridge/names.h"

namespace adcs::bridge {

namespace {

struct Row {
  const char* name;
  bool waited;
  RecordRate full, normal, minimal;  ///< the rate in each profile
};

constexpr RecordRate kEvery = RecordRate::kEvery, k1Hz = RecordRate::kOneHertz,
                     kChange = RecordRate::kOnChange, kNever = RecordRate::kNever;

// full: every topic at every tick (replay.launch needs the sensors). default: every truth
// state and applied command, the mode changes, the mission status and the fault verdicts
// (fsw/faults, small: a declaration is never missed); the other fsw outputs (the estimator's
// health among them), the star tracker
// and the disturbances at 1 Hz; the diagnostics on change; no /tf or /clock
// (both follow from sim/state and the stamps). minimal: what the analysis cannot do without.
const Row kRows[] = {
    {names::topic::kTruthState, true, kEvery, kEvery, kEvery},
    {names::topic::kAppliedCommand, true, kEvery, kEvery, kEvery},
    {names::topic::kMode, true, kEvery, kEvery, kEvery},
    {names::topic::kMissionStatus, true, kEvery, kEvery, kEvery},
    {names::topic::kAttitude, true, kEvery, k1Hz, kNever},
    {names::topic::kEstimatorHealth, true, kEvery, k1Hz, kNever},
    {names::topic::kFaults, true, kEvery, kEvery, kNever},
    {names::topic::kTorqueCommand, true, kEvery, k1Hz, kNever},
    {names::topic::kAllocation, true, kEvery, k1Hz, kNever},
    {names::topic::kActuatorCommand, true, kEvery, k1Hz, kNever},
    {names::topic::kStarTracker, true, kEvery, k1Hz, kNever},
    {names::topic::kDisturbances, true, kEvery, k1Hz, kNever},
    {names::topic::kGyro, true, kEvery, kNever, kNever},
    {names::topic::kWheels, true, kEvery, kNever, kNever},
    {names::topic::kClock, true, kEvery, kNever, kNever},
    {names::topic::kTf, true, kEvery, kNever, kNever},
    {names::topic::kTfStatic, true, kEvery, kEvery, kNever},
    {names::topic::kDiagnostics, false, kEvery, kChange, kNever},
    {names::topic::kRosoutAgg, false, kEvery, kNever, kNever},
};

}  // namespace

std::vector<RecordedTopic> recordPlan(RecordProfile profile) {
  std::vector<RecordedTopic> plan;
  for (const Row& r : kRows) {
    const RecordRate rate = profile == RecordProfile::kFull      ? r.full
                            : profile == RecordProfile::kDefault ? r.normal
                                                                 : r.minimal;
    if (rate != RecordRate::kNever) plan.push_back({r.name, rate, r.waited});
  }
  return plan;
}

}  // namespace adcs::bridge
