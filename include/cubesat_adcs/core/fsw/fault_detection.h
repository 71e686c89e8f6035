// Flight-software actuator fault detection and isolation (beyond the report), from what the
// flight software measures: the extended state observer's disturbance estimate and the
// wheel tachometers. FaultMonitor, the one owner, runs them once per tick and states typed
// verdicts (FaultStatus); the mode manager (SAFE) and the allocator (accommodation) read them.
//
//  - Jet faults: an open jet gives a torque of order |T_thr_j| ~ 5e-4 N m, three orders of
//    magnitude above the environment (gravity gradient, drag, magnetic and SRP together stay
//    below 1e-6 N m for this spacecraft). The momentum residual (MomentumResidual: the
//    unmodelled torque, from the measured rate and the delivered torque only) above
//    stuck_jet_torque_fraction x min_j |T_thr_j| plus its model-error bound for
//    persistence_s is an actuator fault. It is isolated by hypothesis test against the
//    commands: jet j stuck open adds +T_thr_j on every tick j was not commanded, jet j stuck
//    closed removes T_thr_j on every tick it was; each of the eight hypotheses predicts the
//    residual through the residual's own lag, and the fault is the one hypothesis whose
//    prediction has stayed within that fraction of |T_thr_j| plus the bound since the
//    residual rose (docs/results.md "Fault handling in numbers": with these jets, jet 2 stuck
//    closed while it fires looks like jet 4 stuck open, -T_2 = T_4 but for roll; the two
//    part once the commands change, as they do when SAFE stops the jets).
//    (It used the extended state observer's d_est, which at detumbling rates carries the
//    observer's own lag, several 1e-4 N m: docs/results.md "False alarms".)
//  - Wheel failed: the measured momentum change over a tick differs from the commanded
//    h_dot dt by more than wheel_residual_fraction of it, on every tick with a testable
//    command (|h_dot| >= wheel_min_torque_nm) for persistence_s.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

struct FaultDetectionParams {
  double stuck_jet_torque_fraction = 0.0;  ///< threshold and match tolerance, of |T_thr_j| [-]
  double wheel_residual_fraction = 0.0;    ///< momentum residual tolerance, of |h_dot dt| [-]
  double wheel_min_torque_Nm = 0.0;        ///< smaller wheel commands are not tested [N m]
  double persistence_s = 0.0;              ///< a symptom must last this long [s]
  /// Bound on the error of the on-board inertia, ||J_true - J_onboard||_2 [kg m^2]. The
  /// residual sees that error as a torque, |w x dJ w + dJ w_dot| <= ||dJ|| (|w|^2 + |w_dot|),
  /// so the stuck-jet threshold and match tolerance widen by it (MomentumResidual::bound).
  double inertia_uncertainty_kgm2 = 0.0;
  /// Bound on the error of the delivered torque the flight software knows, as a fraction of
  /// it (jet thrust, direction and lever arm, the centre of mass) [-]
  double torque_uncertainty_fraction = 0.0;
  /// Bandwidth of the momentum residual: it follows an unmodelled torque with this rate
  /// (time constant 1 / gain) [1/s]
  double residual_gain_1_s = 0.0;
};

/// The body's generalized-momentum residual (the momentum observer of De Luca and Mattone,
/// ICRA 2003, for a rigid body): with p = J w and the delivered torque T_p (docs/model.md
/// "Attitude determination"),
///   r(t) = K (p(t) - p(0) - integral of (T_p - w x J w + r) dt),
/// so that dr/dt = K (T_u - r): r is the unmodelled torque T_u seen through a first-order
/// lag 1/K, from the measured rate and the delivered torque alone (no estimated state). What
/// the on-board model misses is bounded by
///   b = ||dJ|| |w|^2 + (f + ||dJ|| / J_min) |T_p|
/// (the gyroscopic torque of the inertia error, w x dJ w; its share of the acceleration the
/// delivered torque gives, dJ J^-1 T_p; the torque's own uncertainty f), and `bound` is b
/// through the same lag: |r| <= bound as long as nothing else acts (an environment of
/// < 1e-6 N m aside).
class MomentumResidual {
 public:
  /// Throws std::invalid_argument on an inertia that is not symmetric positive definite or
  /// invalid params.
  MomentumResidual(const Mat3& inertia_B, const FaultDetectionParams& params);
  /// A tick dt_s after the previous one: the body rate measured now (BODY, rad/s, gyro bias
  /// removed) and the torque delivered over that tick (BODY, N m). The first call only
  /// initialises (dt_s ignored).
  void update(const Vec3& omega_B, const Vec3& T_p_B, double dt_s);
  const Vec3& residual_B() const { return r_B_; }
  double bound_Nm() const { return bound_Nm_; }

 private:
  Mat3 J_;
  double dJ_, fraction_, K_, J_min_ = 0.0;
  bool started_ = false;
  Vec3 p0_ = Vec3::Zero(), integral_ = Vec3::Zero(), r_B_ = Vec3::Zero(),
       omega_prev_ = Vec3::Zero();
  double bound_Nm_ = 0.0;
};

/// Every field's key under allocation/fault_detection, unit and bounds.
const ParamTable<FaultDetectionParams>& faultDetectionTable();
/// Throws std::invalid_argument naming the field (faultDetectionTable's bounds).
void validate(const FaultDetectionParams& params);
/// Load "allocation/fault_detection/..." (reader at `allocation`); ConfigError names the key.
FaultDetectionParams loadFaultDetectionParams(const ParamReader& allocation);

/// A fault the flight software declared: which unit, which kind, when.
struct FaultDeclaration {
  enum class Kind { kJetStuckOpen, kJetStuckClosed, kJetNotIsolated, kWheelFailed };
  Kind kind = Kind::kJetStuckOpen;
  int unit = 0;              ///< jet or wheel number 1..4 (0: not isolated)
  double t_s = 0.0;          ///< sim time of the tick it was declared [s]
  double residual_Nm = 0.0;  ///< |momentum residual| then (jet faults) [N m]
  /// One line for logs and diagnostics: what was found and, once the allocator has applied
  /// it (AllocatorStage), what it did about it.
  std::string text;
};
/// "jet_stuck_on", "jet_stuck_off", "jet_fault", "wheel_failed" (the injection names where
/// there is one).
const char* toString(FaultDeclaration::Kind kind);

/// What the jet fault isolation found.
struct JetFault {
  int unit = 0;                                                         ///< jet number 1..4
  FaultDeclaration::Kind kind = FaultDeclaration::Kind::kJetStuckOpen;  ///< open or closed
};

class StuckJetDetector {
 public:
  /// Throws std::invalid_argument on invalid params, dt_s <= 0 or a jet without torque.
  StuckJetDetector(const JetSet& jets, const FaultDetectionParams& params, double dt_s);

  /// Detection only, one tick with the momentum residual (BODY, N m) and its model-error
  /// bound [N m] (MomentumResidual): faultDetected() once the residual has stayed above the
  /// threshold plus the bound for persistence_s (latched). update() calls it.
  void detect(const Vec3& residual_B, double bound_Nm);
  /// Detection and isolation: also the jets commanded over the tick the residual covers
  /// (the previous allocation) and whether the latch valve was open then. Returns the fault
  /// on the tick it is isolated (once); FaultMonitor's use. A fault isolated, a later one
  /// is looked for in the same way (a stuck-closed jet, then a stuck-open one).
  std::optional<JetFault> update(const Vec3& residual_B, double bound_Nm,
                                 const std::array<bool, 4>& jets_commanded, bool valve_open);

  /// The residual has been above the threshold for persistence_s (latched).
  bool faultDetected() const { return detected_; }
  /// Detected and not yet isolated: the residual rose for persistence_s since the latest
  /// isolation.
  bool pending() const { return pending_; }
  /// The residual is above the threshold plus its bound on the latest tick.
  bool residualHigh() const { return high_ticks_ > 0; }
  /// The latest isolated fault (unit 0 while none).
  const JetFault& fault() const { return fault_; }
  double threshold_Nm() const { return threshold_Nm_; }

 private:
  Mat34 torque_B_;
  std::array<double, 4> torque_norm_Nm_{};  ///< |T_thr_j|
  double fraction_;
  double threshold_Nm_;
  double lag_;  ///< the residual's first-order step per tick, min(1, K dt)
  long needed_ticks_;
  long high_ticks_ = 0;
  bool detected_ = false;
  bool pending_ = false;
  JetFault fault_;
  /// Hypotheses 0..3 jet j+1 stuck open, 4..7 jet j-3 stuck closed: the residual each one
  /// predicts, and how many ticks in a row it has matched since the residual rose.
  /// (Eigen leaves a fixed-size vector uninitialised, even in a value-initialised array: the
  /// constructor zeroes them.)
  std::array<Vec3, 8> predicted_;
  std::array<long, 8> match_ticks_{};
};

class WheelFailureDetector {
 public:
  WheelFailureDetector(const FaultDetectionParams& params, double dt_s);

  /// Start of a tick, with the momenta measured now, against the previous tick's command.
  /// Returns the wheel number 1..4 on the tick a failure is declared.
  std::optional<int> update(const Vec4& h_rw_Nms);
  /// The h_dot commanded for the tick now starting (after the allocation).
  void commanded(const Vec4& h_dot_cmd_Nm);

  const std::array<bool, 4>& failed() const { return failed_; }

 private:
  FaultDetectionParams params_;
  double dt_s_;
  long needed_ticks_;
  std::optional<Vec4> h_prev_, h_dot_prev_;
  std::array<long, 4> miss_ticks_{};
  std::array<bool, 4> failed_{};
};

/// The flight software's fault verdicts after one tick: the one owner of fault detection
/// (FaultMonitor) states them; the mode manager (SAFE) and the allocator (accommodation) read
/// them. Latched: a verdict once given stays.
struct FaultStatus {
  double t_s = 0.0;
  /// The momentum residual stayed above the stuck-jet threshold plus its bound for
  /// persistence_s: an actuator fault (a jet stuck open or closed), isolated or not.
  bool jet_fault_detected = false;
  bool jet_fault_pending = false;  ///< detected, not yet isolated
  std::array<bool, 4> jet_stuck_open{};
  std::array<bool, 4> jet_stuck_closed{};
  /// A jet fault that no hypothesis isolated within another persistence_s: the latch valve
  /// must close (only with a latch valve, JetSet::latch_valve).
  bool jet_fault_not_isolated = false;
  std::array<bool, 4> wheel_failed{};
  double residual_Nm = 0.0;   ///< |momentum residual| of the tick [N m]
  double bound_Nm = 0.0;      ///< its model-error bound [N m]
  double threshold_Nm = 0.0;  ///< the stuck-jet threshold (plus the bound: the test) [N m]
  /// The verdicts new this tick, in the order the allocator applies them (jets, the
  /// unisolated jet fault, wheels); text: what was found.
  std::vector<FaultDeclaration> declared;
};

/// Fault detection and isolation of the flight software, once per tick before the mode
/// manager: the stuck-jet detector on the estimate's momentum residual against the jets the
/// previous tick commanded, and the wheel-failure detector on the measured momenta against
/// the previous tick's wheel command.
class FaultMonitor {
 public:
  FaultMonitor(const JetSet& jets, const FaultDetectionParams& params, double dt_s);

  /// Tick at t_s: the estimate's residual and bound, the momenta measured now, and the
  /// flight software's own command of the tick before (what the residual and the momentum
  /// change cover; nullptr on the first tick or when it is missing: the wheels are not
  /// tested, the jets are taken as commanded last). Throws std::invalid_argument on
  /// non-finite inputs.
  const FaultStatus& update(double t_s, const Vec3& residual_B, double bound_Nm,
                            const Vec4& h_rw_Nms, const ActuatorCommand* previous);
  const FaultStatus& status() const { return status_; }

  const StuckJetDetector& jets() const { return jets_; }
  const WheelFailureDetector& wheels() const { return wheels_; }

 private:
  void declareJet(const JetFault& f, double residual_Nm);
  bool latch_valve_;
  StuckJetDetector jets_;
  WheelFailureDetector wheels_;
  long needed_ticks_;
  long unisolated_ticks_ = 0;  ///< detected and still high, no jet isolated, this many ticks
  std::array<bool, 4> jets_commanded_{};
  bool valve_open_ = true;
  /// The latch valve is closed for good: a jet isolated as stuck open, or a jet fault not
  /// isolated (set where either is declared; only with a latch valve).
  bool valve_closed_ = false;
  FaultStatus status_;
};

}  // namespace adcs
