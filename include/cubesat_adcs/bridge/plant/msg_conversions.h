// The plant's messages and core types: the truth (sim/*) and its frames, fault injection,
// and the run (/clock, sim/mission_status, the recorder's progress the truth waits for).
// Conventions as in bridge/common/msg_conversions.h.
#pragma once

#include <cubesat_adcs/Disturbances.h>
#include <cubesat_adcs/InjectFault.h>
#include <cubesat_adcs/MissionStatus.h>
#include <cubesat_adcs/RecorderStatus.h>
#include <cubesat_adcs/TruthState.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>

#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/bridge/common/msg_conversions.h"
#include "cubesat_adcs/core/mission/lockstep.h"
#include "cubesat_adcs/core/mission/record_filter.h"
#include "cubesat_adcs/core/plant/faults.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/stages.h"

namespace adcs::bridge {

// ---- the truth (sim/*)
cubesat_adcs::TruthState toMsg(const TruthSample& truth, const ros::Time& stamp);
/// Every field; tick must agree with header.stamp, h_rw has one element per wheel.
TruthSample fromMsg(const cubesat_adcs::TruthState& m, const TickClock& clock,
                    const UnitCounts& units);
cubesat_adcs::Disturbances disturbancesMsg(const TruthSample& truth, const ros::Time& stamp);
/// The moving frames of tick `truth` for tf, each a child of eci (names.h): ecef (origin at
/// the Earth's centre), lvlh, sun and body (origin at the spacecraft).
std::vector<geometry_msgs::TransformStamped> frameTransforms(const TruthSample& truth,
                                                             const ros::Time& stamp);
/// The fixed frames of the spacecraft, children of body: the star tracker, and for drawing,
/// each jet (x along its thrust, at its position) and each wheel (x along its spin axis).
std::vector<geometry_msgs::TransformStamped> staticFrameTransforms(const PlantConfig& plant,
                                                                   const ros::Time& stamp);

// ---- fault injection
/// Throws std::invalid_argument naming the field (kind, unit, start, duration, gyro_bias).
Fault fromMsg(const cubesat_adcs::InjectFault::Request& req);
cubesat_adcs::InjectFault::Request toMsg(const Fault& f);
/// The reply to a request: the fault as scheduled, or (an empty `scheduled`) refused for
/// `refusal`.
cubesat_adcs::InjectFault::Response faultReply(const std::optional<Fault>& scheduled,
                                               const std::string& refusal = "");

// ---- the run (/clock, sim/mission_status, adcs/recorder_status)
rosgraph_msgs::Clock clockMsg(const ros::Time& stamp);
cubesat_adcs::MissionStatus toMsg(const RunStatus& s, const ros::Time& stamp);
/// adcs/recorder_status: the ledger's progress and per-topic counts, stamped at the tick
/// recorded through (the epoch before the first).
cubesat_adcs::RecorderStatus toMsg(const RecordLedger& ledger, long final_tick,
                                   const std::string& bag, const TickClock& clock);
/// The progress the truth waits for; BadMessage naming the field on an unknown state, a
/// tick outside -1..final_tick or per-topic arrays of different sizes.
RecordProgress fromMsg(const cubesat_adcs::RecorderStatus& m);

}  // namespace adcs::bridge
