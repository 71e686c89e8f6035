// Where ROS messages meet core types, the part both sides of the hardware-in-the-loop split
// share: fields and headers, the sensor and actuator messages that cross the boundary (the
// structs of core/common/interfaces.h), diagnostics, and the one entry point per message
// type of the node base's gated inputs. The side-specific conversions are in
// bridge/plant/msg_conversions.h (the truth, faults, the run), bridge/fsw/msg_conversions.h
// (estimate, torque command, mode) and bridge/ground/msg_conversions.h (the bag's metadata).
// fromMsg() validates every field it reads and throws BadMessage naming the field (so a
// malformed message is rejected before it reaches a stage, and validated once); a per-unit
// array (one element per jet or per wheel) must have the length of the node's configuration
// (UnitCounts), else BadMessage names the field and both lengths; toMsg()
// fills every field of the message. Stamps: toMsg() takes the tick's stamp; fromMsg() of a
// message whose core struct carries a time takes the TickClock and derives t_s from
// header.stamp (BadMessage when off the grid).
#pragma once

#include <cubesat_adcs/ActuationRecord.h>
#include <cubesat_adcs/ActuatorCommand.h>
#include <cubesat_adcs/StarTrackerMeasurement.h>
#include <cubesat_adcs/WheelMeasurement.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Header.h>

#include <array>
#include <boost/array.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cubesat_adcs/bridge/tick_clock.h"
#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/status_report.h"

namespace adcs::bridge {

// ---- fields, headers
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
/// x itself; throws BadMessage "<field>: not finite".
double finite(double x, const std::string& field);
/// How many jets and wheels the node's configuration has: the length every per-unit array of
/// a message must have (4 and 4 today, the core's Vec4 and Mat34; issue 25 generalises).
struct UnitCounts {
  std::size_t jets = 0;
  std::size_t wheels = 0;
};
/// The counts of a configuration's jets and wheels (the plant's or the on-board one).
UnitCounts unitCounts(const JetSet& jets, const WheelSet& wheels);
/// Throws BadMessage "<field>: <size> elements, the configuration has <expected>" unless
/// size == expected.
void checkLength(std::size_t size, std::size_t expected, const std::string& field);
/// A per-unit array of numbers (length `units`, checkLength) -> Vec4; throws BadMessage
/// "<field>: non-finite element".
Vec4 unitsFromMsg(const std::vector<double>& a, std::size_t units, const std::string& field);
std::vector<double> toMsgArray(const Vec4& v);
/// A per-unit array of flags (bool[]: uint8 elements; length `units`, checkLength).
std::array<bool, 4> flagsFromMsg(const std::vector<std::uint8_t>& a, std::size_t units,
                                 const std::string& field);
std::vector<std::uint8_t> toMsgFlags(const std::array<bool, 4>& flags);
geometry_msgs::Point toPoint(const Vec3& v);
/// The time of header.stamp's tick (and the tick in *tick); BadMessage when off the grid.
double timeOf(const std_msgs::Header& h, const TickClock& clock, long* tick = nullptr);
std_msgs::Header header(const ros::Time& stamp, const char* frame);
/// The tf transform of frame `child`, whose DCM from `parent` is A_child_parent, with its
/// origin at origin_parent.
geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent,
                                          const std::string& child, const Mat3& A_child_parent,
                                          const Vec3& origin_parent);

// ---- sensors and actuators (the hardware-in-the-loop interface)
/// sensor_msgs/Imu as REP 145 wants it: no orientation (covariance[0] = -1), no
/// acceleration, the rate with its noise variance sigma^2 on the diagonal.
sensor_msgs::Imu toMsg(const GyroMeasurement& g, const ros::Time& stamp, double sigma_rad_s);
GyroMeasurement fromMsg(const sensor_msgs::Imu& m);
cubesat_adcs::StarTrackerMeasurement toMsg(const StarTrackerMeasurement& s, const ros::Time& stamp);
StarTrackerMeasurement fromMsg(const cubesat_adcs::StarTrackerMeasurement& m);
cubesat_adcs::WheelMeasurement toMsg(const WheelMeasurement& w, const ros::Time& stamp);
WheelMeasurement fromMsg(const cubesat_adcs::WheelMeasurement& m, const UnitCounts& units);
/// The hardware command (actuators/command): jets, wheel rates, latch valve.
cubesat_adcs::ActuatorCommand toMsg(const ActuatorCommand& c, const ros::Time& stamp);
/// The command's fields only; the torques and the propellant rate stay zero (the hardware
/// command carries none).
ActuatorCommand fromMsg(const cubesat_adcs::ActuatorCommand& m, const UnitCounts& units);
/// A record of the tick's actuation (fsw/allocation: the allocator's; sim/applied_command:
/// the truth's): the command with its torques and propellant rate.
cubesat_adcs::ActuationRecord recordMsg(const ActuatorCommand& c, const ros::Time& stamp);
ActuatorCommand fromMsg(const cubesat_adcs::ActuationRecord& m, const UnitCounts& units);

// ---- diagnostics
/// level, message and values of `status` from a core report (name and hardware_id kept).
void toMsg(const StatusReport& r, diagnostic_msgs::DiagnosticStatus& status);

// ---- one entry point per message type, for the node base's gated inputs
// A conversion that takes the TickClock or the UnitCounts is found by argument-dependent
// lookup wherever it is declared (both are of this namespace); one with neither must be
// declared before the template that calls it, as the common ones above are.
namespace detail {
template <class Void, class Msg, class... Args>
struct Converts : std::false_type {};
template <class Msg, class... Args>
struct Converts<
    std::void_t<decltype(fromMsg(std::declval<const Msg&>(), std::declval<const Args&>()...))>, Msg,
    Args...> : std::true_type {};
template <class Msg, class... Args>
inline constexpr bool kConverts = Converts<void, Msg, Args...>::value;
}  // namespace detail

/// fromMsg(m, clock, units), fromMsg(m, clock) or fromMsg(m, units), whichever the message
/// has (the clock where the core struct carries a time, the counts where the message has
/// per-unit arrays), else fromMsg(m).
template <class Msg>
auto fromTickMsg(const Msg& m, const TickClock& clock, const UnitCounts& units) {
  if constexpr (detail::kConverts<Msg, TickClock, UnitCounts>) {
    return fromMsg(m, clock, units);
  } else if constexpr (detail::kConverts<Msg, TickClock>) {
    return fromMsg(m, clock);
  } else if constexpr (detail::kConverts<Msg, UnitCounts>) {
    return fromMsg(m, units);
  } else {
    return fromMsg(m);
  }
}
/// The core struct a message converts to.
template <class Msg>
using CoreOf = decltype(fromTickMsg(std::declval<const Msg&>(), std::declval<const TickClock&>(),
                                    std::declval<const UnitCounts&>()));

}  // namespace adcs::bridge
