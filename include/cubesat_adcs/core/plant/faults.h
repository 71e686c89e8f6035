// Injected hardware faults (beyond the report): what the sim side does wrong on purpose,
// so the flight software can be tested against it. ROS-free; the truth node applies the
// actuator faults, the sensor nodes the sensor faults, and MissionSimulation all of them,
// from the same schedule (config mission/faults, or the sim/inject_fault service).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/status_report.h"
#include "cubesat_adcs/core/common/types.h"
#include "cubesat_adcs/core/plant/truth_dynamics.h"

namespace adcs {

/// The values are those of cubesat_adcs/InjectFault.srv.
enum class FaultKind : std::uint8_t {
  JET_STUCK_OFF = 0,          ///< the jet never opens
  JET_STUCK_ON = 1,           ///< the jet is open whatever the command
  WHEEL_FAILED = 2,           ///< the wheel delivers no torque (h_dot = 0, its h is kept)
  STAR_TRACKER_BLACKOUT = 3,  ///< no valid star tracker output
  GYRO_BIAS_STEP = 4,         ///< a constant rate offset added to the gyro output
};

/// Lower-case name, e.g. "jet_stuck_on" (config spelling).
const char* faultKindName(FaultKind kind);
/// Inverse of faultKindName; throws std::invalid_argument on an unknown name.
FaultKind faultKindFromName(const std::string& name);

/// True for the faults of a jet or a wheel (they need a unit number).
bool faultNeedsUnit(FaultKind kind);

struct Fault {
  FaultKind kind = FaultKind::STAR_TRACKER_BLACKOUT;
  int unit = 0;          ///< jet or wheel number 1..4 (jet_1 .. rw_4); 0 for sensor faults
  double start_s = 0.0;  ///< sim time the fault begins [s]
  double duration_s = std::numeric_limits<double>::infinity();  ///< [s]; inf: to the end
  Vec3 bias_rad_s = Vec3::Zero();  ///< GYRO_BIAS_STEP: offset of the gyro output, BODY [rad/s]

  /// Active over [start_s, start_s + duration_s).
  bool activeAt(double t_s) const { return t_s >= start_s && t_s < start_s + duration_s; }
  /// One line, e.g. "wheel_failed rw_2 from 4000.0 s for 600.0 s".
  std::string describe() const;
};

/// Throws std::invalid_argument naming the field (kind, unit, start_s, duration_s,
/// bias_rad_s) when a fault is not meaningful.
void validate(const Fault& fault);

/// Parse the config spelling "<kind> [unit=N] start=S [duration=D] [bias_deg_s=x,y,z]",
/// e.g. "star_tracker_blackout start=3000 duration=600". Throws std::invalid_argument.
Fault parseFault(const std::string& spec);

/// The faults of a run, applied as pure functions of sim time (deterministic).
class FaultSchedule {
 public:
  FaultSchedule() = default;
  explicit FaultSchedule(const std::vector<Fault>& faults);

  /// Validates and appends.
  void add(const Fault& fault);
  const std::vector<Fault>& faults() const { return faults_; }
  std::vector<Fault> activeAt(double t_s) const;

  /// The command the hardware executes over the tick starting at t_s: stuck jets forced,
  /// failed wheels at zero torque.
  ActuatorCommand applyToActuators(const ActuatorCommand& commanded, double t_s) const;
  bool starTrackerBlackout(double t_s) const;
  /// Sum of the active gyro bias steps, BODY [rad/s].
  Vec3 gyroBias_rad_s(double t_s) const;
  /// The "faults" diagnostic at t_s: WARN while a fault is active, each scheduled fault
  /// listed.
  StatusReport report(double t_s) const;

 private:
  std::vector<Fault> faults_;
};

/// Load the optional string list `faults` of the mission section (absent: no faults);
/// ConfigError names the key and the entry.
FaultSchedule loadFaultSchedule(const ParamReader& mission);

}  // namespace adcs
