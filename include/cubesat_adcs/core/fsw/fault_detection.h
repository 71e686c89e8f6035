// Flight-software actuator fault detection and isolation (beyond the report), from what the
// flight software measures: the extended state observer's disturbance estimate and the
// wheel tachometers. Used by the allocator (accommodation) and the mode manager (SAFE).
//
//  - Jet stuck open: an open jet gives a torque of order |T_thr_j| ~ 5e-4 N m, three orders
//    of magnitude above the environment (gravity gradient, drag, magnetic and SRP together
//    stay below 1e-6 N m for this spacecraft). The observer sees the unmodelled torque as a
//    disturbance: |d_est| above stuck_jet_torque_fraction x min_j |T_thr_j| for
//    persistence_s means an actuator fault; the jet is isolated as the one whose torque
//    matches d_est within that same fraction of its own magnitude.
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
  /// observer sees the gyroscopic torque of that error, |w x dJ w| <= ||dJ|| |w|^2, as a
  /// disturbance, so the stuck-jet threshold and match tolerance widen by ||dJ|| |w|^2.
  double inertia_uncertainty_kgm2 = 0.0;
};

/// Throws std::invalid_argument naming the field.
void validate(const FaultDetectionParams& params);
/// Load "allocation/fault_detection/..." (reader at `allocation`); ConfigError names the key.
FaultDetectionParams loadFaultDetectionParams(const ParamReader& allocation);

class StuckJetDetector {
 public:
  /// Throws std::invalid_argument on invalid params, dt_s <= 0 or a jet without torque.
  StuckJetDetector(const JetSet& jets, const FaultDetectionParams& params, double dt_s);

  /// One tick with the observer's disturbance estimate (BODY, N m) and the estimated body
  /// rate (BODY, rad/s, for the inertia-uncertainty margin). Returns the jet number 1..4 on
  /// the tick it is isolated.
  std::optional<int> update(const Vec3& d_est_B, const Vec3& omega_BN_B);

  /// |d_est| has been above the threshold for persistence_s (latched).
  bool faultDetected() const { return detected_; }
  /// Isolated jet 1..4, 0 while none.
  int stuckJet() const { return stuck_jet_; }
  double threshold_Nm() const { return threshold_Nm_; }

 private:
  Mat34 torque_B_;
  double fraction_;
  double inertia_uncertainty_kgm2_;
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

  /// Before allocating a tick: the estimate's d_est and the measured momenta. A newly
  /// isolated fault is applied to `allocator` (setJetStuckOn / setWheelFailed) and
  /// described in the returned lines (empty when nothing new).
  std::vector<std::string> beforeAllocation(const Vec3& d_est_B, const Vec3& omega_BN_B,
                                            const Vec4& h_rw_Nms, Allocator& allocator);
  /// After allocating: the wheel command now in force.
  void afterAllocation(const AllocatorOutput& out) { wheels_.commanded(out.h_dot_rw_Nm); }

  const StuckJetDetector& jets() const { return jets_; }
  const WheelFailureDetector& wheels() const { return wheels_; }

 private:
  StuckJetDetector jets_;
  WheelFailureDetector wheels_;
};

}  // namespace adcs
