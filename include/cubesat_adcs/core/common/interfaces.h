// What crosses the hardware-in-the-loop boundary between the plant (truth dynamics and
// sensor models) and the flight software: the sensor measurements the flight software
// receives and the actuator command it sends back. These structs mirror the ROS messages
// sensors/gyro, sensors/star_tracker, sensors/wheels and actuators/command field for field
// (include/cubesat_adcs/bridge/common/msg_conversions.h converts), so the headless runner and
// the graph pass the same data. Neither side needs the other's headers to use them.
#pragma once

#include <array>

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Number of stars in one star-tracker measurement (reference report section 5.2).
constexpr int kStarsPerSample = 3;

/// One rate-gyro output (sensors/gyro): the average of the samples of one control tick.
struct GyroMeasurement {
  Vec3 omega_B_rad_s = Vec3::Zero();  ///< measured body rate, BODY [rad/s]
};

/// One star-tracker sample (sensors/star_tracker). When valid is false the star arrays are
/// all zeros: a consumer that ignores the flag gets a degenerate set that Wahba rejects.
struct StarTrackerMeasurement {
  bool valid = false;  ///< usable: a sample tick, not blinded by the Sun, the Earth or a blackout
  bool sun_in_fov = false;    ///< Sun-boresight angle below the Sun exclusion half-angle
  bool earth_in_fov = false;  ///< boresight-to-Earth-centre angle below asin(R_E/r) + margin
  std::array<Vec3, kStarsPerSample> v_N{
      {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}};  ///< catalogue star directions, ECI (unit)
  std::array<Vec3, kStarsPerSample> s_B{
      {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}};  ///< measured star directions, BODY (unit)
};

/// Wheel tachometers (sensors/wheels).
struct WheelMeasurement {
  Vec4 h_rw_Nms = Vec4::Zero();  ///< wheel momenta along their spin axes [N m s]
};

/// The actuator command of one tick (actuators/command), held by the hardware over the
/// tick. The plant executes jet_on and h_dot_rw_Nm; the other fields are the flight
/// software's own bookkeeping (the estimator reads T_p_B). The same struct describes what
/// the hardware actually did (sim/applied_command).
struct ActuatorCommand {
  std::array<bool, 4> jet_on{{false, false, false, false}};  ///< jet j+1 open
  Vec4 h_dot_rw_Nm = Vec4::Zero();  ///< wheel momentum rates (wheel torques) [N m]
  Vec3 T_jets_B = Vec3::Zero();     ///< torque of the open jets about the CoM, BODY [N m]
  /// Delivered torque T_jets - A_RW h_dot - w x A_RW h, BODY [N m] (docs/model.md
  /// "Attitude determination": the T_p of the extended state observer)
  Vec3 T_p_B = Vec3::Zero();
  double propellant_rate_kg_s = 0.0;  ///< open jets x F / (Isp g0) [kg/s]
  /// The propulsion latch valve upstream of every jet (JetSet::latch_valve): closed, no jet
  /// fires, one stuck open included. The flight software closes it on a jet stuck open.
  bool latch_valve_open = true;
};

}  // namespace adcs
