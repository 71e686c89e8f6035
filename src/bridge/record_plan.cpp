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
// state and applied command, the mode changes and the mission status; the fsw outputs (the
// estimator's health among them), the star tracker and the disturbances at 1 Hz; the diagnostics on
// change; no /tf or /clock (both follow from sim/state and the stamps). minimal: what the analysis
// cannot do without.
const Row kRows[] = {
    {names::kTruthState, true, kEvery, kEvery, kEvery},
    {names::kAppliedCommand, true, kEvery, kEvery, kEvery},
    {names::kMode, true, kEvery, kEvery, kEvery},
    {names::kMissionStatus, true, kEvery, kEvery, kEvery},
    {names::kAttitude, true, kEvery, k1Hz, kNever},
    {names::kEstimatorHealth, true, kEvery, k1Hz, kNever},
    {names::kTorqueCommand, true, kEvery, k1Hz, kNever},
    {names::kActuatorCommand, true, kEvery, k1Hz, kNever},
    {names::kStarTrackerTopic, true, kEvery, k1Hz, kNever},
    {names::kDisturbances, true, kEvery, k1Hz, kNever},
    {names::kGyroTopic, true, kEvery, kNever, kNever},
    {names::kWheels, true, kEvery, kNever, kNever},
    {names::kClock, true, kEvery, kNever, kNever},
    {names::kTf, true, kEvery, kNever, kNever},
    {names::kTfStatic, true, kEvery, kEvery, kNever},
    {names::kDiagnostics, false, kEvery, kChange, kNever},
    {names::kRosoutAgg, false, kEvery, kNever, kNever},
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
