#include "cubesat_adcs/core/common/actuators.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace adcs {

Vec4 limitWheelRates(const Vec4& h_dot_cmd_Nm, const Vec4& h_rw_Nms, const WheelSet& wheels,
                     double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) throw std::invalid_argument("dt_s: must be positive");
  const double tau_max = wheels.max_torque_Nm;
  const double h_max = wheels.max_momentum_Nms;
  Vec4 h_dot;
  for (int i = 0; i < 4; ++i) {
    const double h = h_rw_Nms(i);
    const double rate = std::clamp(h_dot_cmd_Nm(i), -tau_max, tau_max);
    // Allowed end-of-step momentum: the limit band, widened to the current value when the
    // wheel is already beyond it, so the clamp never pushes |h_i| further out.
    const double lo = std::min(-h_max, h);
    const double hi = std::max(h_max, h);
    const double h_next = h + rate * dt_s;
    h_dot(i) = (h_next > hi || h_next < lo) ? (std::clamp(h_next, lo, hi) - h) / dt_s : rate;
  }
  return h_dot;
}

namespace {

// The wheel axes are singular when the smallest eigenvalue of A A^T (squared singular value
// of A_RW) is below this fraction of the largest: a condition number of A_RW above 1e6.
// Numerical rank test; exactly coplanar axes give ~1e-16 from round-off.
constexpr double kWheelRankRelativeTolerance = 1e-12;

bool finite(const Vec3& v) { return v.allFinite(); }

// Names of the per-unit maps of `parent/group`: every child that is not one of the group's
// scalar keys, in the sorted order of ParamSource::childKeys. Exactly four are required.
std::vector<std::string> unitNames(const ParamReader& parent, const std::string& group,
                                   const std::set<std::string>& scalars, const std::string& what) {
  std::vector<std::string> names;
  for (const std::string& child : parent.children(group)) {
    if (scalars.count(child) == 0) names.push_back(child);
  }
  if (names.size() != 4) {
    std::ostringstream os;
    os << "must contain exactly 4 " << what << " maps, got " << names.size();
    parent.fail(group, os.str());
  }
  return names;
}

}  // namespace

const ParamTable<JetSet>& jetSetTable() {
  using P = JetSet;
  static const ParamTable<P> table{
      "JetSet",
      {{"thrust_n", "thrust_N", &P::thrust_N, units::si("N"), Bounds::positive(),
        "thrust of one open jet"},
       {"isp_s", "isp_s", &P::isp_s, units::si("s"), Bounds::positive(), "specific impulse"},
       {"min_impulse_bit_ns", "min_impulse_bit_Ns", &P::min_impulse_bit_Ns, units::si("N s"),
        Bounds::positive(), "smallest impulse a jet delivers"}}};
  return table;
}

const ParamTable<WheelSet>& wheelSetTable() {
  using P = WheelSet;
  static const ParamTable<P> table{
      "WheelSet",
      {{"max_torque_nm", "max_torque_Nm", &P::max_torque_Nm, units::si("N m"), Bounds::positive(),
        "per-wheel torque limit"},
       {"max_momentum_nms", "max_momentum_Nms", &P::max_momentum_Nms, units::si("N m s"),
        Bounds::positive(), "per-wheel momentum limit"}}};
  return table;
}

JetSet makeJetSet(double thrust_N, double isp_s, double min_impulse_bit_Ns,
                  const std::array<Vec3, 4>& positions_G,
                  const std::array<double, 4>& inclinations_rad, const Vec3& com_G) {
  JetSet jets;
  jets.thrust_N = thrust_N;
  jets.isp_s = isp_s;
  jets.min_impulse_bit_Ns = min_impulse_bit_Ns;
  validateFields(jetSetTable(), jets);
  if (!finite(com_G)) throw std::invalid_argument("com_G: must be finite");
  for (int j = 0; j < 4; ++j) {
    const std::string idx = std::to_string(j + 1);
    if (!finite(positions_G[j])) {
      throw std::invalid_argument("positions_G[jet " + idx + "]: must be finite");
    }
    if (!std::isfinite(inclinations_rad[j])) {
      throw std::invalid_argument("inclinations_rad[jet " + idx + "]: must be finite");
    }
    const double delta = inclinations_rad[j];
    // docs/model.md "Actuators": d = [0, -cos(delta), sin(delta)], delta from -Y in the y-z plane.
    jets.direction_B[j] = Vec3(0.0, -std::cos(delta), std::sin(delta));
    jets.position_B[j] = positions_G[j] - com_G;
    jets.force_B.col(j) = thrust_N * jets.direction_B[j];
    jets.torque_B.col(j) = jets.position_B[j].cross(Vec3(jets.force_B.col(j)));
  }
  return jets;
}

WheelSet makeWheelSet(const std::array<Vec3, 4>& axes_B, double max_torque_Nm,
                      double max_momentum_Nms) {
  WheelSet wheels;
  wheels.max_torque_Nm = max_torque_Nm;
  wheels.max_momentum_Nms = max_momentum_Nms;
  validateFields(wheelSetTable(), wheels);
  for (int i = 0; i < 4; ++i) {
    const double n = axes_B[i].norm();
    if (!(std::isfinite(n) && n > 0.0)) {
      throw std::invalid_argument("axes_B[wheel " + std::to_string(i + 1) +
                                  "]: must be a finite non-zero vector");
    }
    wheels.A_rw.col(i) = axes_B[i] / n;
  }
  // Singular values of A_RW are the square roots of the eigenvalues of A A^T.
  const Mat3 AAt = wheels.A_rw * wheels.A_rw.transpose();
  const Vec3 lambda =
      Eigen::SelfAdjointEigenSolver<Mat3>(AAt, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(lambda(0) > kWheelRankRelativeTolerance * lambda(2))) {
    std::ostringstream os;
    os << "axes_B: the wheel spin axes do not span 3-D space (eigenvalues of A A^T " << lambda(0)
       << ", " << lambda(1) << ", " << lambda(2) << ")";
    throw std::invalid_argument(os.str());
  }
  wheels.A_rw_pinv = wheels.A_rw.transpose() * AAt.inverse();
  return wheels;
}

JetSet loadJetSet(const ParamReader& actuators, const Vec3& com_G) {
  const ParamReader jets = actuators.sub("jets");
  JetSet scalars;
  loadFields(jets, jetSetTable(), scalars);
  const std::vector<std::string> names = unitNames(
      actuators, "jets", {"thrust_n", "isp_s", "min_impulse_bit_ns", "latch_valve"}, "jet");
  std::array<Vec3, 4> positions_G;
  std::array<double, 4> inclinations_rad{};
  for (int j = 0; j < 4; ++j) {
    const ParamReader jet = jets.sub(names[j]);
    positions_G[j] = jet.vec3("position_m");
    inclinations_rad[j] = jet.number("inclination_deg") * kDegToRad;
  }
  JetSet set = makeJetSet(scalars.thrust_N, scalars.isp_s, scalars.min_impulse_bit_Ns, positions_G,
                          inclinations_rad, com_G);
  set.latch_valve = jets.flag("latch_valve");
  return set;
}

WheelSet loadWheelSet(const ParamReader& actuators) {
  const ParamReader wheels = actuators.sub("wheels");
  WheelSet limits;
  loadFields(wheels, wheelSetTable(), limits);
  const std::vector<std::string> names =
      unitNames(actuators, "wheels", {"max_torque_nm", "max_momentum_nms"}, "wheel");
  std::array<Vec3, 4> axes_B;
  for (int i = 0; i < 4; ++i) {
    const ParamReader wheel = wheels.sub(names[i]);
    axes_B[i] = wheel.vec3("axis");
    if (!(axes_B[i].norm() > 0.0)) wheel.fail("axis", "must be a non-zero vector");
  }
  try {
    return makeWheelSet(axes_B, limits.max_torque_Nm, limits.max_momentum_Nms);
  } catch (const std::invalid_argument& e) {
    actuators.fail("wheels", e.what());
  }
}

}  // namespace adcs
