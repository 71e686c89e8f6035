// The flight software's messages (fsw/*) and core types: the estimate, the torque command,
// the mode and its enums (tied to the message constants by static_assert in the .cpp).
// Nothing of the plant: the flight-software nodes include this and the common conversions
// only (test_repository checks it). Conventions as in bridge/common/msg_conversions.h.
#pragma once

#include <cubesat_adcs/AttitudeEstimate.h>
#include <cubesat_adcs/EstimatorHealth.h>
#include <cubesat_adcs/FaultStatus.h>
#include <cubesat_adcs/GetStatus.h>
#include <cubesat_adcs/ModeStatus.h>
#include <cubesat_adcs/TorqueCommand.h>
#include <geometry_msgs/TransformStamped.h>

#include <cstdint>
#include <string>

#include "cubesat_adcs/bridge/common/msg_conversions.h"
#include "cubesat_adcs/core/common/actuator_config.h"
#include "cubesat_adcs/core/fsw/estimator.h"
#include "cubesat_adcs/core/fsw/mode_manager.h"
#include "cubesat_adcs/core/fsw/stages.h"

namespace adcs::bridge {

// ---- flight software (fsw/*)
cubesat_adcs::AttitudeEstimate toMsg(const AttitudeEstimate& e, const ros::Time& stamp);
AttitudeEstimate fromMsg(const cubesat_adcs::AttitudeEstimate& m, const TickClock& clock);
/// The estimated body frame (body_est, a child of eci) at the spacecraft's position r_N as
/// the flight software knows it (its on-board orbit).
geometry_msgs::TransformStamped estimateTransform(const AttitudeEstimate& e, const Vec3& r_N,
                                                  const ros::Time& stamp);
cubesat_adcs::TorqueCommand toMsg(const TorqueCommand& c, const ros::Time& stamp);
/// The transition is not carried (fsw/mode carries it).
TorqueCommand fromMsg(const cubesat_adcs::TorqueCommand& m, const TickClock& clock);
/// Stamped with the tick of the transition's time.
cubesat_adcs::ModeStatus toMsg(const ModeChange& c, const TickClock& clock);
/// The transition's time from header.stamp (BadMessage when off the grid); both modes known.
ModeChange fromMsg(const cubesat_adcs::ModeStatus& m, const TickClock& clock);
/// fsw/estimator_health (EstimatorStage::health) stamped with the tick's stamp.
cubesat_adcs::EstimatorHealth toMsg(const EstimatorHealth& h, const ros::Time& stamp);
/// Validates every field (known type and source, finite non-negative NIS numbers, a
/// window no longer than the MEKF's largest); t_s from header.stamp.
EstimatorHealth fromMsg(const cubesat_adcs::EstimatorHealth& m, const TickClock& clock);
/// fsw/faults: the fault verdicts of the tick.
cubesat_adcs::FaultStatus toMsg(const FaultStatus& s, const ros::Time& stamp);
/// BadMessage naming the field: a kind outside FaultDeclaration.KIND_*, a unit outside 0..4
/// (1..4 but for the unisolated jet fault), non-finite or negative numbers, per-jet and
/// per-wheel arrays of another length than the configuration's.
FaultStatus fromMsg(const cubesat_adcs::FaultStatus& m, const TickClock& clock,
                    const UnitCounts& units);
/// fsw/get_status: the latest mode change, the time in the mode, the latest error angle and
/// the ticks the mode manager processed.
cubesat_adcs::GetStatus::Response statusMsg(const ModeStage& stage, const TickClock& clock);

// ---- enums (tied to the message constants by static_assert in the .cpp)
Mode modeFromMsg(std::uint8_t value, const std::string& field);
PointingTarget targetFromMsg(std::uint8_t value, const std::string& field);
ActuatorConfig actuatorsFromMsg(std::uint8_t value, const std::string& field);
std::uint8_t toMsg(ActuatorConfig a);

}  // namespace adcs::bridge
