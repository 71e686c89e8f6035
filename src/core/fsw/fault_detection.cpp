#include "cubesat_adcs/core/fsw/fault_detection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace adcs {

namespace {
long ticksFor(double persistence_s, double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) throw std::invalid_argument("dt_s: must be positive");
  return std::max(1L, std::lround(persistence_s / dt_s));
}
}  // namespace

const ParamTable<FaultDetectionParams>& faultDetectionTable() {
  using P = FaultDetectionParams;
  // The tolerances are fractions of a torque, open at both ends: at 0 any residual would be
  // a symptom, at 1 the tolerance would be as large as the torque it tests.
  static const ParamTable<P> table{
      "FaultDetectionParams",
      {{"stuck_jet_torque_fraction", "stuck_jet_torque_fraction", &P::stuck_jet_torque_fraction,
        units::si("-"), Bounds::open(0.0, 1.0), "threshold and match tolerance, of |T_thr_j|"},
       {"wheel_residual_fraction", "wheel_residual_fraction", &P::wheel_residual_fraction,
        units::si("-"), Bounds::open(0.0, 1.0), "momentum residual tolerance, of |h_dot dt|"},
       {"wheel_min_torque_nm", "wheel_min_torque_Nm", &P::wheel_min_torque_Nm, units::si("N m"),
        Bounds::positive(), "smaller wheel commands are not tested"},
       {"persistence_s", "persistence_s", &P::persistence_s, units::si("s"), Bounds::positive(),
        "a symptom must last this long"},
       {"inertia_uncertainty_kgm2", "inertia_uncertainty_kgm2", &P::inertia_uncertainty_kgm2,
        units::si("kg m^2"), Bounds::nonNegative(), "bound on ||J_true - J_onboard||_2"},
       {"torque_uncertainty_fraction", "torque_uncertainty_fraction",
        &P::torque_uncertainty_fraction, units::si("-"), Bounds::closedOpen(0.0, 1.0),
        "bound on the delivered torque's error, of the torque"},
       {"residual_gain_1_s", "residual_gain_1_s", &P::residual_gain_1_s, units::si("1/s"),
        Bounds::positive(), "bandwidth of the momentum residual"}}};
  return table;
}

void validate(const FaultDetectionParams& p) { validateFields(faultDetectionTable(), p); }

FaultDetectionParams loadFaultDetectionParams(const ParamReader& allocation) {
  FaultDetectionParams p;
  loadFields(allocation.sub("fault_detection"), faultDetectionTable(), p);
  return p;
}

MomentumResidual::MomentumResidual(const Mat3& inertia_B, const FaultDetectionParams& params)
    : J_(inertia_B),
      dJ_(params.inertia_uncertainty_kgm2),
      fraction_(params.torque_uncertainty_fraction),
      K_(params.residual_gain_1_s) {
  validate(params);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(J_, Eigen::EigenvaluesOnly);
  J_min_ = eig.eigenvalues()(0);
  if (!(J_.allFinite() && (J_ - J_.transpose()).norm() <= 1e-12 * J_.norm() && J_min_ > 0.0)) {
    throw std::invalid_argument("inertia_B: must be symmetric positive definite");
  }
}

void MomentumResidual::update(const Vec3& omega_B, const Vec3& T_p_B, double dt_s) {
  if (!omega_B.allFinite()) throw std::invalid_argument("omega_B: must be finite");
  if (!T_p_B.allFinite()) throw std::invalid_argument("T_p_B: must be finite");
  if (!started_) {
    started_ = true;
    p0_ = J_ * omega_B;
    omega_prev_ = omega_B;
    return;
  }
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) throw std::invalid_argument("dt_s: must be positive");
  // The integral over the tick: T_p held, the gyroscopic term at the mean rate, r as it was.
  const Vec3 w_mean = 0.5 * (omega_prev_ + omega_B);
  integral_ += (T_p_B - w_mean.cross(J_ * w_mean) + r_B_) * dt_s;
  r_B_ = K_ * (J_ * omega_B - p0_ - integral_);
  const double b = dJ_ * omega_B.squaredNorm() + (fraction_ + dJ_ / J_min_) * T_p_B.norm();
  bound_Nm_ += std::min(1.0, K_ * dt_s) * (b - bound_Nm_);
  omega_prev_ = omega_B;
}

const char* toString(FaultDeclaration::Kind kind) {
  switch (kind) {
    case FaultDeclaration::Kind::kJetStuckOpen:
      return "jet_stuck_on";
    case FaultDeclaration::Kind::kJetStuckClosed:
      return "jet_stuck_off";
    case FaultDeclaration::Kind::kJetNotIsolated:
      return "jet_fault";
    case FaultDeclaration::Kind::kWheelFailed:
      return "wheel_failed";
  }
  return "unknown";
}

StuckJetDetector::StuckJetDetector(const JetSet& jets, const FaultDetectionParams& params,
                                   double dt_s)
    : torque_B_(jets.torque_B),
      fraction_(params.stuck_jet_torque_fraction),
      needed_ticks_(ticksFor(params.persistence_s, dt_s)) {
  validate(params);
  lag_ = std::min(1.0, params.residual_gain_1_s * dt_s);
  predicted_.fill(Vec3::Zero());
  double smallest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 4; ++j) {
    torque_norm_Nm_[static_cast<std::size_t>(j)] = torque_B_.col(j).norm();
    smallest = std::min(smallest, torque_norm_Nm_[static_cast<std::size_t>(j)]);
  }
  if (!(smallest > 0.0)) throw std::invalid_argument("jets.torque_B: every jet needs a torque");
  threshold_Nm_ = fraction_ * smallest;
}

void StuckJetDetector::detect(const Vec3& residual_B, double bound_Nm) {
  if (!residual_B.allFinite()) throw std::invalid_argument("residual_B: must be finite");
  if (!(std::isfinite(bound_Nm) && bound_Nm >= 0.0)) {
    throw std::invalid_argument("bound_Nm: must be non-negative");
  }
  const bool high = residual_B.norm() > threshold_Nm_ + bound_Nm;
  high_ticks_ = high ? high_ticks_ + 1 : 0;
  if (high_ticks_ >= needed_ticks_) detected_ = pending_ = true;
}

std::optional<JetFault> StuckJetDetector::update(const Vec3& residual_B, double bound_Nm,
                                                 const std::array<bool, 4>& jets_commanded,
                                                 bool valve_open) {
  detect(residual_B, bound_Nm);
  const bool high = high_ticks_ > 0;
  // Each hypothesis's unmodelled torque over the tick, through the residual's lag.
  for (std::size_t h = 0; h < predicted_.size(); ++h) {
    const std::size_t j = h % 4;
    const bool open_hypothesis = h < 4;
    const bool commanded = jets_commanded[j];
    Vec3 T_u = Vec3::Zero();
    if (valve_open && open_hypothesis && !commanded) T_u = torque_B_.col(static_cast<int>(j));
    if (valve_open && !open_hypothesis && commanded) T_u = -torque_B_.col(static_cast<int>(j));
    predicted_[h] += lag_ * (T_u - predicted_[h]);
    const double tolerance = fraction_ * torque_norm_Nm_[j] + bound_Nm;
    const bool match = (residual_B - predicted_[h]).norm() < tolerance;
    // A run of matches starts on a tick with the residual up (evidence) and goes on for as
    // long as the hypothesis keeps explaining the residual, up or down.
    auto& n = match_ticks_[h];
    n = match && (high || n > 0) ? n + 1 : 0;
  }
  if (!pending_) return std::nullopt;
  // Exactly one hypothesis still explaining the residual, for at least persistence_s.
  int running = 0;
  std::size_t best = 0;
  for (std::size_t h = 0; h < match_ticks_.size(); ++h) {
    if (match_ticks_[h] > 0) {
      ++running;
      best = h;
    }
  }
  if (running != 1 || match_ticks_[best] < needed_ticks_) return std::nullopt;
  fault_.unit = static_cast<int>(best % 4) + 1;
  fault_.kind =
      best < 4 ? FaultDeclaration::Kind::kJetStuckOpen : FaultDeclaration::Kind::kJetStuckClosed;
  // A later fault needs evidence of its own: a new rise above the threshold for
  // persistence_s and a new run of matches.
  pending_ = false;
  high_ticks_ = 0;
  match_ticks_.fill(0);
  return fault_;
}

WheelFailureDetector::WheelFailureDetector(const FaultDetectionParams& params, double dt_s)
    : params_(params), dt_s_(dt_s), needed_ticks_(ticksFor(params.persistence_s, dt_s)) {
  validate(params);
}

std::optional<int> WheelFailureDetector::update(const Vec4& h_rw_Nms) {
  if (!h_rw_Nms.allFinite()) throw std::invalid_argument("h_rw_Nms: must be finite");
  std::optional<int> declared;
  if (h_prev_ && h_dot_prev_) {
    for (int i = 0; i < 4; ++i) {
      auto& n = miss_ticks_[static_cast<std::size_t>(i)];
      if (failed_[static_cast<std::size_t>(i)]) continue;
      const double expected = (*h_dot_prev_)(i)*dt_s_;
      if (std::abs((*h_dot_prev_)(i)) < params_.wheel_min_torque_Nm) continue;  // not testable
      const double residual = h_rw_Nms(i) - (*h_prev_)(i)-expected;
      n = std::abs(residual) > params_.wheel_residual_fraction * std::abs(expected) ? n + 1 : 0;
      if (n >= needed_ticks_ && !declared) {
        failed_[static_cast<std::size_t>(i)] = true;
        declared = i + 1;
      }
    }
  }
  h_prev_ = h_rw_Nms;
  h_dot_prev_.reset();
  return declared;
}

void WheelFailureDetector::commanded(const Vec4& h_dot_cmd_Nm) {
  if (!h_dot_cmd_Nm.allFinite()) throw std::invalid_argument("h_dot_cmd_Nm: must be finite");
  h_dot_prev_ = h_dot_cmd_Nm;
}

FaultMonitor::FaultMonitor(const JetSet& jets, const FaultDetectionParams& params, double dt_s)
    : latch_valve_(jets.latch_valve),
      jets_(jets, params, dt_s),
      wheels_(params, dt_s),
      needed_ticks_(ticksFor(params.persistence_s, dt_s)) {
  status_.threshold_Nm = jets_.threshold_Nm();
}

void FaultMonitor::declareJet(const JetFault& f, double residual_Nm) {
  const bool open = f.kind == FaultDeclaration::Kind::kJetStuckOpen;
  (open ? status_.jet_stuck_open : status_.jet_stuck_closed)[static_cast<std::size_t>(f.unit - 1)] =
      true;
  if (open && latch_valve_) valve_closed_ = true;
  status_.declared.push_back({f.kind, f.unit, status_.t_s, residual_Nm,
                              "jet_" + std::to_string(f.unit) + " isolated as stuck " +
                                  (open ? "open" : "closed") + " (|residual| " +
                                  std::to_string(residual_Nm) + " N m)"});
}

const FaultStatus& FaultMonitor::update(double t_s, const Vec3& residual_B, double bound_Nm,
                                        const Vec4& h_rw_Nms, const ActuatorCommand* previous) {
  if (!h_rw_Nms.allFinite()) throw std::invalid_argument("h_rw_Nms: must be finite");
  if (previous) {
    wheels_.commanded(previous->h_dot_rw_Nm);
    jets_commanded_ = previous->jet_on;
    valve_open_ = previous->latch_valve_open;
  }
  status_.t_s = t_s;
  status_.declared.clear();
  const double residual_Nm = residual_B.norm();
  if (const auto f = jets_.update(residual_B, bound_Nm, jets_commanded_, valve_open_)) {
    declareJet(*f, residual_Nm);
  }
  // A jet fault that the residual does not match to one hypothesis while it stays up for
  // another persistence_s: the latch valve closes all the same (it is closed already once a
  // stuck-open jet was isolated).
  unisolated_ticks_ = jets_.pending() && jets_.residualHigh() ? unisolated_ticks_ + 1 : 0;
  if (unisolated_ticks_ >= needed_ticks_ && !valve_closed_ && latch_valve_) {
    status_.jet_fault_not_isolated = true;
    valve_closed_ = true;
    status_.declared.push_back(
        {FaultDeclaration::Kind::kJetNotIsolated, 0, t_s, residual_Nm,
         "jet fault not isolated (|residual| " + std::to_string(residual_Nm) + " N m)"});
  }
  if (const auto i = wheels_.update(h_rw_Nms)) {
    status_.wheel_failed[static_cast<std::size_t>(*i - 1)] = true;
    status_.declared.push_back(
        {FaultDeclaration::Kind::kWheelFailed, *i, t_s, 0.0,
         "rw_" + std::to_string(*i) + " declared failed (momentum does not follow the command)"});
  }
  status_.jet_fault_detected = jets_.faultDetected();
  status_.jet_fault_pending = jets_.pending();
  status_.residual_Nm = residual_Nm;
  status_.bound_Nm = bound_Nm;
  return status_;
}

}  // namespace adcs
