// The only place where ROS messages meet core types. fromMsg() validates every field it
// reads and throws BadMessage naming the field (so a malformed message is rejected before
// it reaches a stage, and validated once); toMsg() fills every field of the message.
// Stamps: toMsg() takes the tick's stamp; fromMsg() of a message whose core struct carries a
// time takes the TickClock and derives t_s from header.stamp (BadMessage when off the grid).
#pragma once

#include <cubesat_adcs/ActuatorCommand.h>
#include <cubesat_adcs/AttitudeEstimate.h>
#include <cubesat_adcs/Disturbances.h>
#include <cubesat_adcs/EstimatorHealth.h>
#include <cubesat_adcs/GetStatus.h>
#include <cubesat_adcs/InjectFault.h>
#include <cubesat_adcs/MissionMetadata.h>
#include <cubesat_adcs/MissionStatus.h>
#include <cubesat_adcs/ModeStatus.h>
#include <cubesat_adcs/RecorderStatus.h>
#include <cubesat_adcs/StarTrackerMeasurement.h>
#include <cubesat_adcs/TorqueCommand.h>
#include <cubesat_adcs/TruthState.h>
#include <cubesat_adcs/WheelMeasurement.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3.h>
#include <ros/this_node.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <topic_tools/shape_shifter.h>

#include <boost/array.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "cubesat_adcs/bridge/tick_clock.h"
#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/status_report.h"
#include "cubesat_adcs/core/fsw/estimator.h"
#include "cubesat_adcs/core/fsw/mode_manager.h"
#include "cubesat_adcs/core/fsw/stages.h"
#include "cubesat_adcs/core/mission/lockstep.h"
#include "cubesat_adcs/core/plant/faults.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/stages.h"

namespace adcs::bridge {

// ---- fields
geometry_msgs::Vector3 toMsg(const Vec3& v);
/// Throws BadMessage "<field>: non-finite component".
Vec3 fromMsg(const geometry_msgs::Vector3& v, const std::string& field);
/// Also a unit vector (to 1e-6).
Vec3 unitFromMsg(const geometry_msgs::Vector3& v, const std::string& field);
/// Row-major 9 numbers.
boost::array<double, 9> toArray(const Mat3& A);
/// Row-major 9 numbers -> DCM; throws BadMessage naming `field` when not a rotation.
Mat3 dcmFromArray(const boost::array<double, 9>& a, const std::string& field);
/// Orientation of the frame whose DCM from ECI is A_BN, as tf and geometry_msgs want it
/// (Hamilton, the quaternion of A_BN^T).
geometry_msgs::Quaternion orientationMsg(const Mat3& A_BN);

// ---- plant side (sim/*)
cubesat_adcs::TruthState toMsg(const TruthSample& truth, const ros::Time& stamp);
/// Every field; tick must agree with header.stamp.
TruthSample fromMsg(const cubesat_adcs::TruthState& m, const TickClock& clock);
cubesat_adcs::Disturbances disturbancesMsg(const TruthSample& truth, const ros::Time& stamp);
/// The moving frames of tick `truth` for tf, each a child of eci (names.h): ecef (origin at
/// the Earth's centre), lvlh, sun and body (origin at the spacecraft).
std::vector<geometry_msgs::TransformStamped> frameTransforms(const TruthSample& truth,
                                                             const ros::Time& stamp);
/// The fixed frames of the spacecraft, children of body: the star tracker, and for drawing,
/// each jet (x along its thrust, at its position) and each wheel (x along its spin axis).
std::vector<geometry_msgs::TransformStamped> staticFrameTransforms(const PlantConfig& plant,
                                                                   const ros::Time& stamp);

// ---- sensors and actuators (the hardware-in-the-loop interface)
/// sensor_msgs/Imu as REP 145 wants it: no orientation (covariance[0] = -1), no
/// acceleration, the rate with its noise variance sigma^2 on the diagonal.
sensor_msgs::Imu toMsg(const GyroMeasurement& g, const ros::Time& stamp, double sigma_rad_s);
GyroMeasurement fromMsg(const sensor_msgs::Imu& m);
cubesat_adcs::StarTrackerMeasurement toMsg(const StarTrackerMeasurement& s, const ros::Time& stamp);
StarTrackerMeasurement fromMsg(const cubesat_adcs::StarTrackerMeasurement& m);
cubesat_adcs::WheelMeasurement toMsg(const WheelMeasurement& w, const ros::Time& stamp);
WheelMeasurement fromMsg(const cubesat_adcs::WheelMeasurement& m);
cubesat_adcs::ActuatorCommand toMsg(const ActuatorCommand& c, const ros::Time& stamp);
ActuatorCommand fromMsg(const cubesat_adcs::ActuatorCommand& m);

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
/// fsw/get_status: the latest mode change, the time in the mode, the latest error angle and
/// the ticks the mode manager processed.
cubesat_adcs::GetStatus::Response statusMsg(const ModeStage& stage, const TickClock& clock);

// ---- enums (tied to the message constants by static_assert in the .cpp)
Mode modeFromMsg(std::uint8_t value, const std::string& field);
PointingTarget targetFromMsg(std::uint8_t value, const std::string& field);
ActuatorConfig actuatorsFromMsg(std::uint8_t value, const std::string& field);
std::uint8_t toMsg(ActuatorConfig a);

// ---- diagnostics
/// level, message and values of `status` from a core report (name and hardware_id kept).
void toMsg(const StatusReport& r, diagnostic_msgs::DiagnosticStatus& status);

// ---- the run (/clock, sim/mission_status, adcs/metadata)
rosgraph_msgs::Clock clockMsg(const ros::Time& stamp);
cubesat_adcs::MissionStatus toMsg(const RunStatus& s, const ros::Time& stamp);
/// What a bag says about its run: the software version, the plant's mission constants and
/// both sides' configuration as YAML (from `params`, the node's whole parameter view).
cubesat_adcs::MissionMetadata metadataMsg(const PlantConfig& plant, const MapParamSource& params,
                                          const std::string& actuators,
                                          const std::string& software_version,
                                          const ros::Time& stamp);
/// The connection header of a latched topic carrying M, for a message written into a bag
/// (rosbag play then republishes it latched).
template <class M>
boost::shared_ptr<ros::M_string> latchedHeader(const std::string& topic) {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["latching"] = "1";
  (*h)["callerid"] = ros::this_node::getName();
  (*h)["topic"] = topic;
  (*h)["type"] = ros::message_traits::datatype<M>();
  (*h)["md5sum"] = ros::message_traits::md5sum<M>();
  (*h)["message_definition"] = ros::message_traits::definition<M>();
  return h;
}
/// adcs/recorder_status: the ledger's progress and per-topic counts, stamped at the tick
/// recorded through (the epoch before the first).
cubesat_adcs::RecorderStatus toMsg(const RecordLedger& ledger, long final_tick,
                                   const std::string& bag, const TickClock& clock);
/// The progress the truth waits for; BadMessage naming the field on an unknown state, a
/// tick outside -1..final_tick or per-topic arrays of different sizes.
RecordProgress fromMsg(const cubesat_adcs::RecorderStatus& m);
/// header.stamp of a serialized message whose first field is a std_msgs/Header (seq,
/// stamp.secs, stamp.nsecs, ...); ros::Time() when it is too short to have one.
ros::Time headerStamp(const topic_tools::ShapeShifter& m);

// ---- fault injection
/// Throws std::invalid_argument naming the field (kind, unit, start, duration, gyro_bias).
Fault fromMsg(const cubesat_adcs::InjectFault::Request& req);
cubesat_adcs::InjectFault::Request toMsg(const Fault& f);
/// The reply to a request: the fault as scheduled, or (an empty `scheduled`) refused for
/// `refusal`.
cubesat_adcs::InjectFault::Response faultReply(const std::optional<Fault>& scheduled,
                                               const std::string& refusal = "");

// ---- one entry point per message type, for the node base's gated inputs
namespace detail {
template <class Msg, class = void>
struct StampedConversion : std::false_type {};
template <class Msg>
struct StampedConversion<Msg, std::void_t<decltype(fromMsg(std::declval<const Msg&>(),
                                                           std::declval<const TickClock&>()))>>
    : std::true_type {};
}  // namespace detail

/// fromMsg(m, clock) where the core struct carries a time, else fromMsg(m).
template <class Msg>
auto fromTickMsg(const Msg& m, const TickClock& clock) {
  if constexpr (detail::StampedConversion<Msg>::value) {
    return fromMsg(m, clock);
  } else {
    return fromMsg(m);
  }
}
/// The core struct a message converts to.
template <class Msg>
using CoreOf = decltype(fromTickMsg(std::declval<const Msg&>(), std::declval<const TickClock&>()));

// ---- estimator health
/// fsw/estimator_health (EstimatorStage::health) stamped with the tick's stamp.
cubesat_adcs::EstimatorHealth toMsg(const EstimatorHealth& h, const ros::Time& stamp);
/// Validates every field (known type and source, finite non-negative NIS numbers, a
/// window no longer than the MEKF's largest); t_s from header.stamp.
EstimatorHealth fromMsg(const cubesat_adcs::EstimatorHealth& m, const TickClock& clock);

}  // namespace adcs::bridge
