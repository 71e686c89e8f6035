#include "cubesat_adcs/core/fsw/allocator.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cubesat_adcs/core/common/spacecraft.h"

namespace adcs {

namespace {

int popCount(unsigned mask) { return static_cast<int>(std::bitset<4>(mask).count()); }

[[noreturn]] void invalid(const std::string& name, const std::string& what, double value) {
  std::ostringstream os;
  os << name << ": " << what << ", got " << value;
  throw std::invalid_argument(os.str());
}

}  // namespace

JetSelector::JetSelector(const JetSet& jets, double tie_relative_tolerance)
    : tie_relative_tolerance_(tie_relative_tolerance) {
  if (!(std::isfinite(tie_relative_tolerance) && tie_relative_tolerance >= 0.0)) {
    invalid("tie_relative_tolerance", "must be a non-negative finite number",
            tie_relative_tolerance);
  }
  if (!jets.torque_B.allFinite()) throw std::invalid_argument("jets.torque_B: must be finite");
  for (unsigned mask = 0; mask < 16; ++mask) {
    Vec3 t = Vec3::Zero();
    for (int j = 0; j < 4; ++j) {
      if ((mask >> j) & 1U) t += jets.torque_B.col(j);
    }
    torque_B_[mask] = t;
    max_torque_norm_Nm_ = std::max(max_torque_norm_Nm_, t.norm());
    order_[mask] = mask;
  }
  std::stable_sort(order_.begin(), order_.end(),
                   [](unsigned a, unsigned b) { return popCount(a) < popCount(b); });
}

JetSelection JetSelector::select(const Vec3& T_request_B, unsigned required_mask) const {
  if (!T_request_B.allFinite()) throw std::invalid_argument("T_request_B: must be finite");
  if (required_mask > 15U) invalid("required_mask", "must be 0..15", required_mask);
  std::array<double, 16> residual{};
  double best = std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < 16; ++mask) {
    residual[mask] = (T_request_B - torque_B_[mask]).norm();
    if ((mask & required_mask) == required_mask) best = std::min(best, residual[mask]);
  }
  const double tie_Nm = tie_relative_tolerance_ * (T_request_B.norm() + max_torque_norm_Nm_);
  unsigned chosen = required_mask;
  for (unsigned mask : order_) {
    if ((mask & required_mask) == required_mask && residual[mask] <= best + tie_Nm) {
      chosen = mask;
      break;
    }
  }
  JetSelection s = selection(chosen);
  s.residual_Nm = residual[chosen];
  return s;
}

JetSelection JetSelector::selectDamping(const Vec3& T_request_B, const Vec3& p_B,
                                        unsigned required_mask) const {
  if (!T_request_B.allFinite()) throw std::invalid_argument("T_request_B: must be finite");
  if (!p_B.allFinite()) throw std::invalid_argument("p_B: must be finite");
  if (required_mask > 15U) invalid("required_mask", "must be 0..15", required_mask);
  // The fewest-jets order breaks ties, as in select(); 0 is never worse than a combination
  // that does not reduce the residual.
  const double tie_Nm = tie_relative_tolerance_ * (T_request_B.norm() + max_torque_norm_Nm_);
  unsigned chosen = required_mask, least_adding = required_mask;
  double best = std::numeric_limits<double>::infinity();
  double least = std::numeric_limits<double>::infinity();
  for (unsigned mask : order_) {
    if ((mask & required_mask) != required_mask) continue;
    const double adds = torque_B_[mask].dot(p_B);  // d|p|^2/dt / 2
    if (adds < least) {
      least = adds;
      least_adding = mask;
    }
    const double residual = (T_request_B - torque_B_[mask]).norm();
    if (adds <= 0.0 && residual < best - tie_Nm) {
      best = residual;
      chosen = mask;
    }
  }
  if (!std::isfinite(best)) chosen = least_adding;
  JetSelection s = selection(chosen);
  s.residual_Nm = (T_request_B - torque_B_[chosen]).norm();
  return s;
}

JetSelection JetSelector::selection(unsigned mask) const {
  if (mask > 15U) invalid("mask", "must be 0..15", mask);
  JetSelection s;
  s.mask = mask;
  s.count = popCount(mask);
  for (int j = 0; j < 4; ++j) s.on[j] = ((mask >> j) & 1U) != 0;
  s.torque_B = torque_B_[mask];
  return s;
}

JetSelection selectJets(const JetSet& jets, const Vec3& T_c_B) {
  return JetSelector(jets).select(T_c_B);
}

const ParamTable<AllocationParams>& allocationParamTable() {
  using P = AllocationParams;
  static const ParamTable<P> table{
      "AllocationParams",
      {{"desaturation_tau_s", "desaturation_tau_s", &P::desaturation_tau_s, units::si("s"),
        Bounds::positive(), "tau_d in h_dot = -h / tau_d"},
       {"wheel_probe_torque_nm", "wheel_probe_torque_Nm", &P::wheel_probe_torque_Nm,
        units::si("N m"), Bounds::nonNegative(), "null-space probe torque (0: off)"},
       {"wheel_probe_period_s", "wheel_probe_period_s", &P::wheel_probe_period_s, units::si("s"),
        Bounds::positive(), "period of the probe's square wave"},
       {"desaturation_done/null_floor_fraction", "null_floor_fraction", &P::null_floor_fraction,
        units::si("-"), Bounds::closed(0.0, 1.0),
        "null-space momentum below this fraction of h_max counts as bled"},
       {"desaturation_done/null_bleed_fraction_per_tick", "null_bleed_fraction_per_tick",
        &P::null_bleed_fraction_per_tick, units::si("-"), Bounds::closed(0.0, 1.0),
        "... or shrinking by less than this fraction of itself per tick"}}};
  return table;
}

void validate(const AllocationParams& p) { validateFields(allocationParamTable(), p); }

AllocationParams loadAllocationParams(const ParamReader& r) {
  AllocationParams p;
  loadFields(r, allocationParamTable(), p);
  return p;
}

namespace {
/// The unit vector spanning the null space of P (a projector onto a 1-D space), 0 when P is
/// zero: its largest column, normalised, with the first non-zero entry positive.
Vec4 nullDirection(const Mat4& P) {
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    if (P.col(i).norm() > P.col(best).norm()) best = i;
  }
  const Vec4 v = P.col(best);
  return v.norm() > 1e-9 ? Vec4(v / v.norm()) : Vec4::Zero();
}
}  // namespace

bool wheelMomentumHigh(const Vec4& h_rw_Nms, const WheelSet& wheels, double fraction) {
  return (h_rw_Nms.array().abs() > fraction * wheels.max_momentum_Nms).any();
}

Allocator::Allocator(JetSet jets, WheelSet wheels, const Mat3& inertia_B, AllocationParams params)
    : jets_(std::move(jets)),
      wheels_(std::move(wheels)),
      inertia_B_(inertia_B),
      params_(params),
      selector_(jets_) {
  validate(params_);
  principalMoments(inertia_B_, "inertia_B");
  if (!(wheels_.max_torque_Nm > 0.0 && wheels_.max_momentum_Nms > 0.0)) {
    throw std::invalid_argument("wheels: limits must be positive (build with makeWheelSet)");
  }
  if (!(jets_.thrust_N > 0.0 && jets_.isp_s > 0.0)) {
    throw std::invalid_argument("jets: thrust and Isp must be positive (build with makeJetSet)");
  }
  A_rw_pinv_ = wheels_.A_rw_pinv;
  null_projector_ = Mat4::Identity() - A_rw_pinv_ * wheels_.A_rw;
  null_B_ = nullDirection(null_projector_);
}

void Allocator::setJetStuckOn(int unit) {
  if (unit < 1 || unit > 4) invalid("unit", "jet number must be 1..4", unit);
  jet_stuck_on_[static_cast<std::size_t>(unit - 1)] = true;
  if (jets_.latch_valve) {
    latch_valve_closed_ = true;  // it stops the stuck jet, and every other
  } else {
    required_jets_mask_ |= 1U << static_cast<unsigned>(unit - 1);
  }
}

void Allocator::setJetStuckOff(int unit) {
  if (unit < 1 || unit > 4) invalid("unit", "jet number must be 1..4", unit);
  jet_stuck_off_[static_cast<std::size_t>(unit - 1)] = true;
  selector_ = JetSelector(usableJets(jets_, jet_stuck_off_));
}

JetSet usableJets(const JetSet& jets, const std::array<bool, 4>& stuck_closed) {
  JetSet usable = jets;
  for (int j = 0; j < 4; ++j) {
    if (stuck_closed[static_cast<std::size_t>(j)]) usable.torque_B.col(j).setZero();
  }
  return usable;
}

DesaturationMonitor::DesaturationMonitor(const JetSet& jets, const WheelSet& wheels,
                                         const AllocationParams& params, double dt_s)
    : jets_(jets), wheels_(wheels), params_(params), dt_s_(dt_s), selector_(jets) {}

void DesaturationMonitor::observe(const Vec4& h) {
  // The allocator bleeds the null-space momentum by dt / tau_d per tick while it desaturates.
  const double null_now = (h - wheels_.A_rw_pinv * (wheels_.A_rw * h)).norm();
  null_bleeding_ =
      null_now > params_.null_floor_fraction * wheels_.max_momentum_Nms &&
      null_previous_Nms_ - null_now > params_.null_bleed_fraction_per_tick * null_previous_Nms_;
  null_previous_Nms_ = null_now;
}

bool DesaturationMonitor::removed(const Vec4& h) const {
  return momentumAtPulseQuantum(wheels_.A_rw * h, selector_, dt_s_) && !null_bleeding_;
}

void DesaturationMonitor::setJetStuckOff(int unit) {
  if (unit < 1 || unit > 4) invalid("unit", "jet number must be 1..4", unit);
  if (jet_stuck_off_[static_cast<std::size_t>(unit - 1)]) return;
  jet_stuck_off_[static_cast<std::size_t>(unit - 1)] = true;
  selector_ = JetSelector(usableJets(jets_, jet_stuck_off_));
}

void Allocator::setWheelFailed(int unit) {
  if (unit < 1 || unit > 4) invalid("unit", "wheel number must be 1..4", unit);
  wheel_failed_[static_cast<std::size_t>(unit - 1)] = true;
  // Pseudo-inverse over the remaining wheels: A_m^T (A_m A_m^T)^-1 with the failed columns
  // zeroed, so a failed wheel is never commanded. Fewer than three wheels in general
  // position cannot make an arbitrary torque: then the jets take over (wheelsUsable()).
  Mat34 A_m = wheels_.A_rw;
  for (int i = 0; i < 4; ++i) {
    if (wheel_failed_[static_cast<std::size_t>(i)]) A_m.col(i).setZero();
  }
  const Mat3 AAt = A_m * A_m.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(AAt, Eigen::EigenvaluesOnly);
  const Vec3 lambda = eig.eigenvalues();  // ascending
  const double smallest = lambda(0), largest = lambda(2);
  wheels_usable_ = smallest > 1e-6 * largest;
  A_rw_pinv_ = wheels_usable_ ? Mat43(A_m.transpose() * AAt.inverse()) : Mat43::Zero();
  // Null-space motion over the healthy wheels only (none is left with three).
  Mat4 healthy = Mat4::Zero();
  for (int i = 0; i < 4; ++i)
    healthy(i, i) = wheel_failed_[static_cast<std::size_t>(i)] ? 0.0 : 1.0;
  null_projector_ = wheels_usable_ ? Mat4(healthy - A_rw_pinv_ * A_m) : Mat4::Zero();
  null_B_ = nullDirection(null_projector_);  // three wheels left: none, and no probe
}

AllocatorOutput Allocator::allocate(const AllocatorInput& in) {
  if (!in.T_c_B.allFinite()) throw std::invalid_argument("T_c_B: must be finite");
  if (!in.omega_BN_B.allFinite()) throw std::invalid_argument("omega_BN_B: must be finite");
  if (!in.h_rw_Nms.allFinite()) throw std::invalid_argument("h_rw_Nms: must be finite");
  if (!(std::isfinite(in.dt_s) && in.dt_s > 0.0)) invalid("dt_s", "must be positive", in.dt_s);

  const Vec3& w = in.omega_BN_B;
  const Vec3 Ah = wheels_.A_rw * in.h_rw_Nms;
  AllocatorOutput out;
  out.latch_valve_open = !latch_valve_closed_;
  if (latch_valve_closed_ && !wheels_usable_) {
    // No actuator left: nothing is commanded (T_p = -w x A h).
  } else if ((in.config == ActuatorConfig::kJets && !latch_valve_closed_) || !wheels_usable_) {
    // Jets only: they deliver T_c; the wheels hold. A damping law's jets never add to the
    // body's momentum.
    out.T_jets_request_B = in.T_c_B;
    const Vec3 p_B = inertia_B_ * w;
    selectJets(out, out.T_jets_request_B, in.damping ? &p_B : nullptr);
  } else {
    // With the latch valve closed the wheels do what the jets were asked for, and nothing
    // can be dumped.
    const bool dump = in.desaturating && !latch_valve_closed_;
    if (dump) {
      // Desaturation (docs/model.md "Actuators"): each tick the jets fire the combination
      // that removes the most stored momentum A h for the impulse it spends
      // (desaturationPulse), whole ticks at a time; the wheels absorb its torque below.
      const unsigned mask = desaturationPulse(Ah, selector_, in.dt_s, required_jets_mask_);
      out.T_jets_request_B = -Ah / in.dt_s;
      const JetSelection sel = selector_.selection(mask);
      out.jet_on = sel.on;
      out.jets_open = sel.count;
      out.T_jets_B = sel.torque_B;
    } else if (required_jets_mask_ != 0U) {
      // Jets only when one is stuck open: the others balance it as well as they can.
      selectJets(out, Vec3::Zero());
    }
    // Eq. (14) with the delivered jet torque moved to the wheels' side: the wheels absorb
    // exactly what the jets deliver, so the body still sees T_c and the jets' momentum goes
    // out of the system instead of into the body.
    Vec4 cmd = -A_rw_pinv_ * (in.T_c_B - out.T_jets_B + w.cross(inertia_B_ * w) + w.cross(Ah));
    // While desaturating, also bleed the momentum the four wheels store in their null
    // space (A n = 0: it never reaches the body, so the jets cannot remove it).
    if (dump) {
      // Scaled so that no wheel goes past its torque limit: a clamped null-space command
      // would no longer be in the null space and would torque the body.
      const Vec4 bleed = -null_projector_ * in.h_rw_Nms / params_.desaturation_tau_s;
      double scale = 1.0;
      for (int i = 0; i < 4; ++i) {
        const double room = bleed(i) > 0.0   ? wheels_.max_torque_Nm - cmd(i)
                            : bleed(i) < 0.0 ? -wheels_.max_torque_Nm - cmd(i)
                                             : 0.0;
        if (bleed(i) != 0.0) scale = std::min(scale, std::max(0.0, room / bleed(i)));
      }
      cmd += scale * bleed;
    } else {
      cmd += probe(in.dt_s);
    }
    out.h_dot_rw_Nm = limitWheelRates(cmd, in.h_rw_Nms, wheels_, in.dt_s);
  }
  out.T_p_B = deliveredTorque_B(out.T_jets_B, wheels_, out.h_dot_rw_Nm, w, Ah);
  out.propellant_rate_kg_s = out.jets_open * jets_.massFlowPerJet_kg_s();
  return out;
}

Vec4 Allocator::probe(double dt_s) {
  const long half = std::max(1L, std::lround(0.5 * params_.wheel_probe_period_s / dt_s));
  const double sign = (probe_ticks_++ / half) % 2 == 0 ? 1.0 : -1.0;
  return sign * params_.wheel_probe_torque_Nm * null_B_;
}

void Allocator::selectJets(AllocatorOutput& out, const Vec3& T_select_B, const Vec3* p_B) const {
  const JetSelection sel = p_B ? selector_.selectDamping(T_select_B, *p_B, required_jets_mask_)
                               : selector_.select(T_select_B, required_jets_mask_);
  out.jet_on = sel.on;
  out.jets_open = sel.count;
  out.T_jets_B = sel.torque_B;
}

unsigned desaturationPulse(const Vec3& H_w_B, const JetSelector& jets, double dt_s,
                           unsigned required_mask) {
  if (!H_w_B.allFinite()) throw std::invalid_argument("H_w_B: must be finite");
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) invalid("dt_s", "must be positive", dt_s);
  if (required_mask > 15U) invalid("required_mask", "must be 0..15", required_mask);
  const Vec3 base = H_w_B + jets.combinationTorque_B(required_mask) * dt_s;
  const double now = base.norm();
  unsigned best = required_mask;
  double best_left = now;
  for (unsigned mask = 0; mask < 16; ++mask) {
    if ((mask & required_mask) != required_mask || mask == required_mask) continue;
    const Vec3 pulse =
        (jets.combinationTorque_B(mask) - jets.combinationTorque_B(required_mask)) * dt_s;
    const double left = (base + pulse).norm();
    if (now - left >= kDesaturationPulseEfficiency * pulse.norm() && left < best_left) {
      best = mask;
      best_left = left;
    }
  }
  return best;
}

bool momentumAtPulseQuantum(const Vec3& H_w_B, const JetSelector& jets, double dt_s,
                            unsigned required_mask) {
  return desaturationPulse(H_w_B, jets, dt_s, required_mask) == required_mask;
}

}  // namespace adcs
