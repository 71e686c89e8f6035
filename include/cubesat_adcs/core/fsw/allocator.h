// Flight-software torque allocation: turns the commanded control torque T_c into jet
// on/off states and reaction-wheel momentum rates (report sections 6.1-6.2, eqs. 13-16,
// docs/model.md "Actuators"), and reports the torque actually delivered for the observer.
//
// Delivered torque T_p. The truth dynamics (docs/model.md "Actuators") is
//   I w_dot = T_ext + T_jets - w x (I w + A h) - A h_dot,
// and the extended state observer (docs/model.md "Attitude determination") models it as
//   I w_dot = -w x I w + T_p + T_ext.
// T_p is therefore defined as T_p = T_jets - A h_dot - w x A h, with A = A_RW, h the
// measured wheel momenta, h_dot the commanded (clamped) wheel momentum rates and w the
// estimated body rate. With unsaturated wheels, eq. (14) makes T_p = T_c + w x I w, so the
// body sees I w_dot = T_c + T_ext.
#pragma once

#include <array>

#include "cubesat_adcs/core/common/actuator_config.h"
#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Two jet combinations are tied when their residuals |T - T_thr u| differ by at most this
/// fraction of (|T| + largest combination torque); a floating-point tolerance, not a model
/// parameter (e.g. all four jets open give a zero torque couple up to round-off).
constexpr double kJetTieRelativeTolerance = 1e-9;

/// One jet combination u in {0,1}^4 (report eq. 13).
struct JetSelection {
  std::array<bool, 4> on{};      ///< on[j]: jet j+1 open
  unsigned mask = 0;             ///< bit j set when jet j+1 is open (the "pattern index")
  int count = 0;                 ///< number of open jets
  Vec3 torque_B = Vec3::Zero();  ///< delivered jet torque T_thr u, BODY [N m]
  double residual_Nm = 0.0;      ///< |T_request - T_thr u| [N m]
};

/// Exhaustive search over the 16 jet combinations with their torques precomputed.
/// Among the combinations whose residual is within the tie tolerance of the minimum, the
/// one with the fewest open jets wins, then the lowest mask.
class JetSelector {
 public:
  explicit JetSelector(const JetSet& jets,
                       double tie_relative_tolerance = kJetTieRelativeTolerance);

  /// Best combination for the requested torque T_request_B [N m, BODY] among those that
  /// open every jet of required_mask (a jet known to be stuck open).
  JetSelection select(const Vec3& T_request_B, unsigned required_mask = 0U) const;
  /// The same among the combinations that take angular momentum from the body, or at least
  /// add none: T_thr u . p_B <= 0 for the body's momentum p_B = J w [N m s, BODY] (with no
  /// momentum in the wheels, d|p|^2/dt = 2 p . T: |p| cannot grow), whatever the request. A
  /// rate-damping law asks for more torque than the jets have (detumbling: up to 100 times),
  /// and the combination nearest such a request in the residual's sense can pump momentum
  /// into another axis (docs/results.md "Detumbling that stalls"). When no allowed
  /// combination qualifies (a stuck-open jet), the one adding the least.
  JetSelection selectDamping(const Vec3& T_request_B, const Vec3& p_B,
                             unsigned required_mask = 0U) const;
  /// The combination `mask` (0..15) as a selection (residual 0: nothing was requested).
  JetSelection selection(unsigned mask) const;
  /// T_thr u for the combination `mask` (0..15) [N m, BODY].
  const Vec3& combinationTorque_B(unsigned mask) const { return torque_B_.at(mask); }
  /// Largest |T_thr u| over the 16 combinations [N m].
  double maxTorqueNorm_Nm() const { return max_torque_norm_Nm_; }

 private:
  std::array<Vec3, 16> torque_B_;
  std::array<unsigned, 16> order_{};  ///< masks sorted by (open jets, mask)
  double max_torque_norm_Nm_ = 0.0;
  double tie_relative_tolerance_ = 0.0;
};

/// Convenience: JetSelector(jets).select(T_c_B).
JetSelection selectJets(const JetSet& jets, const Vec3& T_c_B);

/// Desaturation law parameters (docs/model.md "Actuators", config/allocation.yaml). When and for
/// how long to desaturate is the mode machine's decision (ModeParams, config/control.yaml).
struct AllocationParams {
  double desaturation_tau_s = 0.0;  ///< tau_d in h_dot = -h / tau_d [s]
  /// A square wave of this torque in the healthy wheels' null space (no torque on the body):
  /// every wheel is commanded at every tick, so a failed one shows within the failure
  /// detector's persistence however quiet the pointing (0: off) [N m]
  double wheel_probe_torque_Nm = 0.0;
  double wheel_probe_period_s = 0.0;  ///< ... and its period [s]
  /// A desaturation is done once no pulse would fire and the wheels' null-space momentum
  /// (A n = 0) no longer bleeds away (DesaturationMonitor): below this fraction of h_max ...
  double null_floor_fraction = 0.0;
  /// ... or shrinking by less than this fraction of itself per tick [-]
  double null_bleed_fraction_per_tick = 0.0;
};

/// Every field's key under allocation, unit and bounds.
const ParamTable<AllocationParams>& allocationParamTable();
/// Throws std::invalid_argument naming the field when a value is not physical
/// (allocationParamTable's bounds).
void validate(const AllocationParams& params);

/// Load "allocation/..." (reader positioned at `allocation`); ConfigError names the key.
AllocationParams loadAllocationParams(const ParamReader& r);

/// True when any |h_i| > fraction * max_momentum_Nms (docs/model.md: fraction 0.8).
bool wheelMomentumHigh(const Vec4& h_rw_Nms, const WheelSet& wheels, double fraction);

/// Fraction of a pulse's impulse that must go into removing stored momentum for the pulse
/// to fire: |H| - |H + T dt| >= kDesaturationPulseEfficiency |T dt|. Below it a pulse mostly
/// moves the momentum to another axis (or back and forth) and spends propellant for little.
inline constexpr double kDesaturationPulseEfficiency = 0.5;

/// The desaturation pulse for one tick of dt_s: among the jet combinations that open every
/// jet of required_mask, the one that leaves the least stored wheel momentum |H_w + T dt|
/// (H_w = A_RW h [N m s, BODY]; the wheels absorb the jet torque T, so their momentum moves
/// by T dt), provided it removes at least kDesaturationPulseEfficiency of its impulse;
/// otherwise required_mask (no extra jet). Greedy and monotone: |H_w| never grows by a
/// pulse, so the jets cannot limit-cycle; what is left is below about 3/4 of the smallest
/// pulse along its direction.
unsigned desaturationPulse(const Vec3& H_w_B, const JetSelector& jets, double dt_s,
                           unsigned required_mask = 0U);

/// True when no pulse would fire (desaturationPulse gives required_mask): as far as a
/// desaturation can take the stored momentum. The mode machine ends a desaturation here.
bool momentumAtPulseQuantum(const Vec3& H_w_B, const JetSelector& jets, double dt_s,
                            unsigned required_mask = 0U);

/// The allocator's measure of a desaturation's progress, on the measured wheel momenta of
/// each tick: the momentum is removed when the jets cannot reduce |A h| any further
/// (momentumAtPulseQuantum, over the jets not isolated as stuck closed) and the wheels'
/// null-space momentum no longer bleeds away (below null_floor_fraction of h_max, or
/// shrinking by less than null_bleed_fraction_per_tick: a failed wheel's share cannot move).
/// The mode machine ends a desaturation on it.
class DesaturationMonitor {
 public:
  DesaturationMonitor(const JetSet& jets, const WheelSet& wheels, const AllocationParams& params,
                      double dt_s);
  /// One tick's measured momenta (updates the null-space trend).
  void observe(const Vec4& h_rw_Nms);
  /// Removed as far as a desaturation can take it, for momenta h_rw_Nms and the trend so far.
  bool removed(const Vec4& h_rw_Nms) const;
  /// The jet (1..4) is stuck closed: no pulse uses it (as Allocator::setJetStuckOff; again:
  /// no-op).
  void setJetStuckOff(int unit);

 private:
  JetSet jets_;
  WheelSet wheels_;
  AllocationParams params_;
  double dt_s_;
  JetSelector selector_;
  std::array<bool, 4> jet_stuck_off_{};
  double null_previous_Nms_ = 0.0;  ///< |null-space part of h| at the previous tick
  bool null_bleeding_ = false;      ///< it shrank since then (a desaturation bleeds it)
};

/// The jets a selection may use: `jets` with the torque of each jet stuck closed zeroed (every
/// combination with it then ties with the one without, and the fewer jets win).
JetSet usableJets(const JetSet& jets, const std::array<bool, 4>& stuck_closed);

/// Inputs of one allocation step (flight-software knowledge only).
struct AllocatorInput {
  ActuatorConfig config = ActuatorConfig::kJets;
  bool desaturating = false;  ///< desaturation window active (ignored for kJets)
  /// T_c is a rate-damping law's (detumbling, the SAFE rate hold; dampsRate): the jets
  /// never fire a combination that adds angular momentum (JetSelector::selectDamping).
  bool damping = false;
  Vec3 T_c_B = Vec3::Zero();       ///< commanded control torque, BODY [N m]
  Vec3 omega_BN_B = Vec3::Zero();  ///< estimated body rate, BODY [rad/s]
  Vec4 h_rw_Nms = Vec4::Zero();    ///< measured wheel momenta [N m s]
  double dt_s = 0.0;               ///< control step the commands are held for [s]
};

/// Commands and bookkeeping of one allocation step.
struct AllocatorOutput {
  std::array<bool, 4> jet_on{};          ///< jet j+1 open during the step
  int jets_open = 0;                     ///< number of open jets
  Vec4 h_dot_rw_Nm = Vec4::Zero();       ///< commanded wheel momentum rate (wheel torque) [N m]
  Vec3 T_jets_B = Vec3::Zero();          ///< torque of the open jets T_thr u, BODY [N m]
  Vec3 T_jets_request_B = Vec3::Zero();  ///< torque the jets were asked for, BODY [N m]
  Vec3 T_p_B = Vec3::Zero();             ///< delivered torque T_jets - A h_dot - w x A h [N m]
  double propellant_rate_kg_s = 0.0;     ///< jets_open * F / (Isp g0) [kg/s]
  bool latch_valve_open = true;          ///< false once closed on a jet fault
};

/// The allocator of the flight software. Modes:
///  - kJets: jets asked for T_c, h_dot = 0.
///  - kWheelsAndJets, not desaturating: h_dot = -A+ (T_c + w x I w + w x A h) (eq. 14),
///    limited by limitWheelRates; jets off.
///  - kWheelsAndJets, desaturating: each tick the jets fire desaturationPulse(A h) (the
///    combination that removes the most stored momentum for the impulse it spends, whole
///    ticks, so small momenta are removed too); then the wheels absorb exactly what the jets
///    deliver,
///    h_dot = -A+ (T_c - T_jets + w x I w + w x A h), plus a null-space bleed of the wheels'
///    internal momentum. The body still sees T_c while the momentum leaves the system.
///    T_p as in the file comment (eq. 16).
///  - kWheelsAndJets, both: plus the null-space probe (AllocationParams), which the body never
///    sees.
/// The fault accommodation below changes the wheels used and the jet combinations allowed.
class Allocator {
 public:
  /// Throws std::invalid_argument when inertia_B is not symmetric positive definite or
  /// params are invalid.
  Allocator(JetSet jets, WheelSet wheels, const Mat3& inertia_B, AllocationParams params);

  /// One step; throws std::invalid_argument on non-finite inputs or dt_s <= 0 (state
  /// unchanged). Not const: a desaturation carries the undelivered jet impulse between ticks.
  AllocatorOutput allocate(const AllocatorInput& in);

  /// Fault accommodation (from the flight software's fault detection). A jet stuck open
  /// (unit 1..4): with a latch valve (JetSet::latch_valve) the valve is closed, which stops
  /// it, and no jet fires again (the wheels do what the jets did; no desaturation); without
  /// one every later selection includes the jet, so the others can balance it and the
  /// reported T_p counts it. A failed wheel: eq. (14) and the desaturation use the remaining
  /// wheels only; when they no longer span 3-D, the jets take over. Throws
  /// std::invalid_argument on a unit outside 1..4.
  void setJetStuckOn(int unit);
  /// A jet stuck closed (unit 1..4): no selection opens it again (its torque is taken out of
  /// the combination table, so every combination with it ties with the one without and the
  /// fewer jets win).
  void setJetStuckOff(int unit);
  void setWheelFailed(int unit);
  /// Closes the latch valve (a jet fault that could not be isolated); no-op without one.
  void closeLatchValve() { latch_valve_closed_ = jets_.latch_valve; }
  bool latchValveClosed() const { return latch_valve_closed_; }
  const std::array<bool, 4>& jetsStuckOn() const { return jet_stuck_on_; }
  const std::array<bool, 4>& jetsStuckOff() const { return jet_stuck_off_; }
  const std::array<bool, 4>& wheelsFailed() const { return wheel_failed_; }
  bool wheelsUsable() const { return wheels_usable_; }

  const JetSet& jets() const { return jets_; }
  const WheelSet& wheels() const { return wheels_; }
  const AllocationParams& params() const { return params_; }
  const JetSelector& jetSelector() const { return selector_; }

 private:
  JetSet jets_;
  WheelSet wheels_;
  Mat3 inertia_B_;
  AllocationParams params_;
  JetSelector selector_;
  /// p_B: a damping selection for that body momentum (selectDamping), else the nearest.
  void selectJets(AllocatorOutput& out, const Vec3& T_select_B, const Vec3* p_B = nullptr) const;
  /// The null-space probe for this tick (advances its square wave).
  Vec4 probe(double dt_s);

  Mat43 A_rw_pinv_ = Mat43::Zero();     ///< pseudo-inverse over the healthy wheels
  Mat4 null_projector_ = Mat4::Zero();  ///< onto the healthy wheels' null space of A_RW
  std::array<bool, 4> jet_stuck_on_{};
  std::array<bool, 4> jet_stuck_off_{};
  std::array<bool, 4> wheel_failed_{};
  unsigned required_jets_mask_ = 0U;
  bool wheels_usable_ = true;
  bool latch_valve_closed_ = false;
  Vec4 null_B_ = Vec4::Zero();  ///< unit vector of the healthy wheels' null space (0: none)
  long probe_ticks_ = 0;        ///< allocations made with the wheels (the probe's clock)
};

}  // namespace adcs
