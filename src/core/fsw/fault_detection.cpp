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
void check(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(field) + ": " + what);
}
}  // namespace

void validate(const FaultDetectionParams& p) {
  check(std::isfinite(p.stuck_jet_torque_fraction) && p.stuck_jet_torque_fraction > 0.0 &&
            p.stuck_jet_torque_fraction < 1.0,
        "stuck_jet_torque_fraction", "must be in (0, 1)");
  check(std::isfinite(p.wheel_residual_fraction) && p.wheel_residual_fraction > 0.0 &&
            p.wheel_residual_fraction < 1.0,
        "wheel_residual_fraction", "must be in (0, 1)");
  check(std::isfinite(p.wheel_min_torque_Nm) && p.wheel_min_torque_Nm > 0.0, "wheel_min_torque_nm",
        "must be positive");
  check(std::isfinite(p.persistence_s) && p.persistence_s > 0.0, "persistence_s",
        "must be positive");
  check(std::isfinite(p.inertia_uncertainty_kgm2) && p.inertia_uncertainty_kgm2 >= 0.0,
        "inertia_uncertainty_kgm2", "must be non-negative");
}

FaultDetectionParams loadFaultDetectionParams(const ParamReader& allocation) {
  const ParamReader r = allocation.sub("fault_detection");
  FaultDetectionParams p;
  p.stuck_jet_torque_fraction = r.inRange("stuck_jet_torque_fraction", 1e-3, 0.99);
  p.wheel_residual_fraction = r.inRange("wheel_residual_fraction", 1e-3, 0.99);
  p.wheel_min_torque_Nm = r.positive("wheel_min_torque_nm");
  p.persistence_s = r.positive("persistence_s");
  p.inertia_uncertainty_kgm2 = r.inRange("inertia_uncertainty_kgm2", 0.0, 1.0);
  return p;
}

StuckJetDetector::StuckJetDetector(const JetSet& jets, const FaultDetectionParams& params,
                                   double dt_s)
    : torque_B_(jets.torque_B),
      fraction_(params.stuck_jet_torque_fraction),
      inertia_uncertainty_kgm2_(params.inertia_uncertainty_kgm2),
      needed_ticks_(ticksFor(params.persistence_s, dt_s)) {
  validate(params);
  double smallest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 4; ++j) smallest = std::min(smallest, torque_B_.col(j).norm());
  if (!(smallest > 0.0)) throw std::invalid_argument("jets.torque_B: every jet needs a torque");
  threshold_Nm_ = fraction_ * smallest;
}

std::optional<int> StuckJetDetector::update(const Vec3& d_est_B, const Vec3& omega_BN_B) {
  if (!d_est_B.allFinite()) throw std::invalid_argument("d_est_B: must be finite");
  if (!omega_BN_B.allFinite()) throw std::invalid_argument("omega_BN_B: must be finite");
  // What the observer may see from the on-board inertia's error at this rate.
  const double margin_Nm = inertia_uncertainty_kgm2_ * omega_BN_B.squaredNorm();
  const bool high = d_est_B.norm() > threshold_Nm_ + margin_Nm;
  high_ticks_ = high ? high_ticks_ + 1 : 0;
  if (high_ticks_ >= needed_ticks_) detected_ = true;
  if (stuck_jet_ != 0) return std::nullopt;
  for (int j = 0; j < 4; ++j) {
    const Vec3 t = torque_B_.col(j);
    auto& n = match_ticks_[static_cast<std::size_t>(j)];
    n = high && (d_est_B - t).norm() < fraction_ * t.norm() + margin_Nm ? n + 1 : 0;
    if (n >= needed_ticks_) {
      stuck_jet_ = j + 1;
      detected_ = true;
      return stuck_jet_;
    }
  }
  return std::nullopt;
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

AllocatorFdir::AllocatorFdir(const JetSet& jets, const FaultDetectionParams& params, double dt_s)
    : jets_(jets, params, dt_s), wheels_(params, dt_s) {}

std::vector<std::string> AllocatorFdir::beforeAllocation(const Vec3& d_est_B,
                                                         const Vec3& omega_BN_B,
                                                         const Vec4& h_rw_Nms,
                                                         Allocator& allocator) {
  std::vector<std::string> events;
  if (const auto j = jets_.update(d_est_B, omega_BN_B)) {
    allocator.setJetStuckOn(*j);
    events.push_back("jet_" + std::to_string(*j) + " isolated as stuck open (|d_est| " +
                     std::to_string(d_est_B.norm()) +
                     " N m): always opened, balanced by the others");
  }
  if (const auto i = wheels_.update(h_rw_Nms)) {
    allocator.setWheelFailed(*i);
    events.push_back("rw_" + std::to_string(*i) +
                     " declared failed (momentum does not follow the command): " +
                     (allocator.wheelsUsable() ? "allocating over the remaining wheels"
                                               : "too few wheels left, jets take over"));
  }
  return events;
}

}  // namespace adcs
