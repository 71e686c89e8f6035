// The mode manager of the flight software, ROS-free: on-board guidance, the mode machine
// and the control law of the current mode, one update per control tick. The ROS node and
// the headless runner both drive this class, so they command the same torques.
#pragma once

#include <optional>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/fsw/allocator.h"
#include "cubesat_adcs/core/fsw/control_laws.h"
#include "cubesat_adcs/core/fsw/estimator.h"
#include "cubesat_adcs/core/fsw/fault_detection.h"
#include "cubesat_adcs/core/fsw/guidance.h"
#include "cubesat_adcs/core/fsw/mode_machine.h"

namespace adcs {

/// Output of one mode-manager tick: what the allocator needs, and what is logged.
struct TorqueCommand {
  double t_s = 0.0;
  Mode mode = Mode::DETUMBLE_COARSE;
  Vec3 T_c_B = Vec3::Zero();                         ///< commanded control torque, BODY [N m]
  ActuatorConfig actuators = ActuatorConfig::kJets;  ///< who delivers T_c this tick
  bool desaturate = false;                           ///< wheels dump momentum, jets compensate
  PointingTarget target = PointingTarget::NONE;
  Mat3 A_TN = Mat3::Identity();  ///< target attitude (identity when NONE)
  double error_angle_rad = 0.0;  ///< estimated error to the target (NaN when none)
  bool sunlit = true;            ///< on-board eclipse state
  bool pericenter_crossed = false;
  std::optional<Transition> transition;  ///< set on the tick a mode change happened
};

class ModeManager {
 public:
  /// `actuators` is the mission's configuration (jets or wheels_and_jets); detumbling
  /// always uses the jets, as the report does; SAFE (not in the report) holds the rate with
  /// the mission's actuators. A desaturation ends on the allocator's DesaturationMonitor
  /// (`allocation`, dt_s); SAFE follows the fault verdicts of each tick (FaultStatus).
  ModeManager(const ModeParams& modes, const ControlParams& control, const Mat3& inertia_B,
              const JetSet& jets, const WheelSet& wheels, ActuatorConfig actuators,
              const AllocationParams& allocation, double dt_s, OnboardGuidance guidance,
              Mode initial, double t0_s);

  /// One tick with the estimate of this tick, the measured wheel momenta and the fault
  /// verdicts of the tick (FaultStage).
  TorqueCommand update(const AttitudeEstimate& estimate, const Vec4& h_rw_Nms,
                       const FaultStatus& faults);

  /// A restarted mode manager joining a running mission: re-enter the mode the current
  /// state calls for (ModeMachine::resumeMode) at estimate.t_s instead of detumbling from
  /// scratch. Returns the transition, whose reason says so. Call before the first update().
  Transition resume(const AttitudeEstimate& estimate, const Vec4& h_rw_Nms,
                    const FaultStatus& faults);

  /// Commanded mode change (fsw/set_mode), judged with the latest inputs.
  CommandResult command(Mode target);

  Mode mode() const { return machine_.mode(); }
  ActuatorConfig actuators() const { return actuators_; }
  const ModeMachine& machine() const { return machine_; }
  /// The fault verdicts of the latest tick.
  const FaultStatus& faults() const { return faults_; }

 private:
  ModeInputs inputs(const AttitudeEstimate& e, const GuidanceSample& g, const Vec4& h) const;
  /// The tick's verdicts: a jet isolated as stuck closed leaves the desaturation's pulses.
  void takeVerdicts(const FaultStatus& faults);
  /// SAFE's command: Sun pointing (docs/model.md "Modes").
  void safe(TorqueCommand& c, const AttitudeEstimate& e, const GuidanceSample& g);

  ModeMachine machine_;
  ControlParams control_;
  PointingGains gains_;
  PointingGains wheel_gains_;  ///< SAFE with the jets isolated points with the wheels
  WheelSet wheels_;
  ActuatorConfig actuators_;
  OnboardGuidance guidance_;
  ModeInputs last_inputs_;
  FaultStatus faults_;
  DesaturationMonitor desaturation_;
  bool jets_latch_valve_;
  bool safe_desaturating_ = false;  ///< SAFE is dumping wheel momentum with the jets
};

}  // namespace adcs
