// Flight-software actuator fault detection and isolation (beyond the report), from what the
// flight software measures: the extended state observer's disturbance estimate and the
// wheel tachometers. Used by the allocator (accommodation) and the mode manager (SAFE).
//
//  - Jet stuck open: an open jet gives a torque of order |T_thr_j| ~ 5e-4 N m, three orders
//    of magnitude above the environment (gravity gradient, drag, magnetic and SRP together
//    stay below 1e-6 N m for this spacecraft). The momentum residual (MomentumResidual: the
//    unmodelled torque, from the measured rate and the delivered torque only) above
//    stuck_jet_torque_fraction x min_j |T_thr_j| plus its model-error bound for
//    persistence_s means an actuator fault; the jet is isolated as the one whose torque
//    matches the residual within that same fraction of its own magnitude plus the bound.
//    (It used the extended state observer's d_est, which at detumbling rates carries the
//    observer's own lag, several 1e-4 N m: docs/results.md "False alarms".)
//  - Wheel failed: the measured momentum change over a tick differs from the commanded
//    h_dot dt by more than wheel_residual_fraction of it, on every tick with a testable
//    command (|h_dot| >= wheel_min_torque_nm) for persistence_s.
// A jet stuck closed shows only while that jet is needed and is not isolated here.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/types.h"
#include "cubesat_adcs/core/fsw/allocator.h"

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
/// "Estimation"),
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
  Vec3 p0_ = Vec3::Zero(), integral_ = Vec3::Zero(), r_B_ = Vec3::Zero(), omega_prev_ = Vec3::Zero();
  double bound_Nm_ = 0.0;
};

/// Throws std::invalid_argument naming the field.
void validate(const FaultDetectionParams& params);
/// Load "allocation/fault_detection/..." (reader at `allocation`); ConfigError names the key.
FaultDetectionParams loadFaultDetectionParams(const ParamReader& allocation);

class StuckJetDetector {
 public:
  /// Throws std::invalid_argument on invalid params, dt_s <= 0 or a jet without torque.
  StuckJetDetector(const JetSet& jets, const FaultDetectionParams& params, double dt_s);

  /// One tick with the momentum residual (BODY, N m) and its model-error bound [N m]
  /// (MomentumResidual). Returns the jet number 1..4 on the tick it is isolated.
  std::optional<int> update(const Vec3& residual_B, double bound_Nm);

  /// |d_est| has been above the threshold for persistence_s (latched).
  bool faultDetected() const { return detected_; }
  /// Isolated jet 1..4, 0 while none.
  int stuckJet() const { return stuck_jet_; }
  double threshold_Nm() const { return threshold_Nm_; }

 private:
  Mat34 torque_B_;
  double fraction_;
  double threshold_Nm_;
  long needed_ticks_;
  long high_ticks_ = 0;
  std::array<long, 4> match_ticks_{};
  bool detected_ = false;
  int stuck_jet_ = 0;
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

/// The allocator's fault detection, isolation and recovery, one call either side of each
/// allocation; the allocator node and MissionSimulation both run it.
class AllocatorFdir {
 public:
  AllocatorFdir(const JetSet& jets, const FaultDetectionParams& params, double dt_s);

  /// Before allocating a tick: the estimate's momentum residual and its bound, and the
  /// measured momenta. A newly isolated fault is applied to `allocator` (setJetStuckOn /
  /// setWheelFailed) and described in the returned lines (empty when nothing new).
  std::vector<std::string> beforeAllocation(const Vec3& residual_B, double bound_Nm,
                                            const Vec4& h_rw_Nms, Allocator& allocator);
  /// After allocating: the wheel command now in force.
  void afterAllocation(const AllocatorOutput& out) { wheels_.commanded(out.h_dot_rw_Nm); }

  const StuckJetDetector& jets() const { return jets_; }
  const WheelFailureDetector& wheels() const { return wheels_; }

 private:
  StuckJetDetector jets_;
  WheelFailureDetector wheels_;
  long needed_ticks_;
  long unisolated_ticks_ = 0;  ///< detected, no jet isolated, for this many ticks
};

}  // namespace adcs
