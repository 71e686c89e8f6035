#include "cubesat_adcs/core/fsw/control_laws.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {

/// A detumble gain as configured: a scale times per-axis weights (the member is their product).
struct AxisGain {
  double gain_Nms = 0.0;
  Vec3 weights = Vec3::Zero();
};

const ParamTable<AxisGain>& axisGainTable(bool coarse) {
  using P = AxisGain;
  const auto make = [](const char* gain_key, const char* weights_key) {
    return ParamTable<P>{"AxisGain",
                         {{gain_key, "gain_Nms", &P::gain_Nms, units::si("N m s"),
                           Bounds::positive(), "rate gain scale"}},
                         {{weights_key, "weights", &P::weights, units::si("-"), Bounds::positive(),
                           "per-axis weights of the scale"}}};
  };
  static const ParamTable<P> coarse_table = make("coarse_gain_nms", "coarse_axis_weights");
  static const ParamTable<P> fine_table = make("fine_gain_nms", "fine_axis_weights");
  return coarse ? coarse_table : fine_table;
}

Vec3 loadAxisGain(const ParamReader& r, bool coarse) {
  AxisGain g;
  loadFields(r, axisGainTable(coarse), g);
  return g.gain_Nms * g.weights;
}

void requirePositive(double value, const std::string& name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(name + " must be positive and finite, got " +
                                std::to_string(value));
  }
}

Vec3 rateDamping(const Vec3& k_Nms, double cutoff_rad_s, const Vec3& omega_B, const Vec3& d_B) {
  if (omega_B.norm() < cutoff_rad_s) return Vec3::Zero();
  return -k_Nms.cwiseProduct(omega_B) - d_B;
}

}  // namespace

const ParamTable<DetumbleParams>& detumbleParamTable() {
  using P = DetumbleParams;
  static const ParamTable<P> table{
      "DetumbleParams",
      {{"coarse_cutoff_rad_s", "coarse_cutoff_rad_s", &P::coarse_cutoff_rad_s, units::si("rad/s"),
        Bounds::nonNegative(), "phase 1 off below this |w_gyro|"},
       {"fine_cutoff_rad_s", "fine_cutoff_rad_s", &P::fine_cutoff_rad_s, units::si("rad/s"),
        Bounds::nonNegative(), "phase 2 off below this |w_est|"}},
      {{nullptr, "k_w1_Nms", &P::k_w1_Nms, units::si("N m s"), Bounds::positive(),
        "coarse_gain_nms * coarse_axis_weights"},
       {nullptr, "k_w2_Nms", &P::k_w2_Nms, units::si("N m s"), Bounds::positive(),
        "fine_gain_nms * fine_axis_weights"}}};
  return table;
}

const ParamTable<PointingGainSet>& pointingGainSetTable(ActuatorConfig config) {
  using P = PointingGainSet;
  // Keys relative to "control": the set's name is part of each.
  const auto make = [](const char* kp, const char* kd, const char* max_torque) {
    return ParamTable<P>{"PointingGainSet",
                         {{kp, "kp_Nm", &P::kp_Nm, units::si("N m/rad"), Bounds::positive(),
                           "proportional gain scale"},
                          {kd, "kd_Nms", &P::kd_Nms, units::si("N m s/rad"), Bounds::positive(),
                           "derivative gain scale"},
                          {max_torque, "max_torque_Nm", &P::max_torque_Nm, units::si("N m"),
                           Bounds::positive(), "per-axis torque bound scale"}}};
  };
  static const ParamTable<P> jets =
      make("pointing/jets/kp_nm", "pointing/jets/kd_nms", "pointing/jets/max_torque_nm");
  static const ParamTable<P> wheels =
      make("pointing/wheels/kp_nm", "pointing/wheels/kd_nms", "pointing/wheels/max_torque_nm");
  return config == ActuatorConfig::kJets ? jets : wheels;
}

const ParamTable<PointingParams>& pointingParamTable() {
  using P = PointingParams;
  static const ParamTable<P> table{
      "PointingParams",
      {{"dead_zone_nm", "dead_zone_Nm", &P::dead_zone_Nm, units::si("N m"), Bounds::nonNegative(),
        "T_c zeroed below this |T_c|"}}};
  return table;
}

void validate(const DetumbleParams& p) { validateFields(detumbleParamTable(), p); }

void validate(const PointingParams& p) {
  validateFields(pointingParamTable(), p);
  validateFields(pointingGainSetTable(ActuatorConfig::kJets), p.jets);
  validateFields(pointingGainSetTable(ActuatorConfig::kWheelsAndJets), p.wheels);
}

ControlParams loadControlParams(const ParamReader& control) {
  ControlParams p;
  const ParamReader d = control.sub("detumble");
  p.detumble.k_w1_Nms = loadAxisGain(d, true);
  p.detumble.k_w2_Nms = loadAxisGain(d, false);
  loadFields(d, detumbleParamTable(), p.detumble);

  loadFields(control, pointingGainSetTable(ActuatorConfig::kJets), p.pointing.jets);
  loadFields(control, pointingGainSetTable(ActuatorConfig::kWheelsAndJets), p.pointing.wheels);
  loadFields(control.sub("pointing"), pointingParamTable(), p.pointing);
  return p;
}

PointingGains makePointingGains(const PointingParams& params, ActuatorConfig config,
                                const Mat3& inertia_B) {
  const bool jets = config == ActuatorConfig::kJets;
  const PointingGainSet& s = jets ? params.jets : params.wheels;
  validateFields(pointingGainSetTable(config), s);
  validateFields(pointingParamTable(), params);
  requirePositive(inertia_B(0, 0), "inertia Ixx");
  requirePositive(inertia_B(1, 1), "inertia Iyy");
  requirePositive(inertia_B(2, 2), "inertia Izz");

  const Vec3 scale(inertia_B(0, 0) / inertia_B(2, 2), inertia_B(1, 1) / inertia_B(2, 2), 1.0);
  PointingGains g;
  g.kp_Nm = s.kp_Nm * scale;
  g.kd_Nms = s.kd_Nms * scale;
  g.max_torque_Nm = s.max_torque_Nm * scale;
  g.dead_zone_Nm = params.dead_zone_Nm;
  return g;
}

Vec3 detumbleCoarseTorque(const DetumbleParams& params, const Vec3& omega_gyro_B) {
  return rateDamping(params.k_w1_Nms, params.coarse_cutoff_rad_s, omega_gyro_B, Vec3::Zero());
}

Vec3 detumbleFineTorque(const DetumbleParams& params, const Vec3& omega_est_B,
                        const Vec3& d_est_B) {
  return rateDamping(params.k_w2_Nms, params.fine_cutoff_rad_s, omega_est_B, d_est_B);
}

Vec3 safeRateHoldTorque(const DetumbleParams& params, const Vec3& omega_est_B,
                        const Vec3& d_est_B) {
  return detumbleFineTorque(params, omega_est_B, d_est_B);
}

Vec3 attitudeErrorVector(const Mat3& A_e) {
  return 0.5 * Vec3(A_e(1, 2) - A_e(2, 1), A_e(2, 0) - A_e(0, 2), A_e(0, 1) - A_e(1, 0));
}

PointingResult pointingTorque(const PointingGains& gains, const Mat3& A_BN_est, const Mat3& A_TN,
                              const Vec3& omega_BN_B_est, const Vec3& omega_TN_T) {
  PointingResult r;
  const Mat3 A_e = A_BN_est * A_TN.transpose();
  r.alpha = attitudeErrorVector(A_e);
  r.error_angle_rad = rotationAngle(A_e);
  r.omega_ref_B = A_e * omega_TN_T;
  const Vec3 T = -gains.kp_Nm.cwiseProduct(r.alpha) -
                 gains.kd_Nms.cwiseProduct(omega_BN_B_est - r.omega_ref_B);
  r.T_c_B = T.cwiseMax(-gains.max_torque_Nm).cwiseMin(gains.max_torque_Nm);
  if (r.T_c_B.norm() < gains.dead_zone_Nm) r.T_c_B.setZero();
  return r;
}

}  // namespace adcs
