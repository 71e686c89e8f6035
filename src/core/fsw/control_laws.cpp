#include "cubesat_adcs/core/fsw/control_laws.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {

// Per-axis weights of a detumble gain: every weight must be positive.
Vec3 axisWeights(const ParamReader& r, const std::string& name) {
  const Vec3 w = r.vec3(name);
  for (int i = 0; i < 3; ++i) {
    if (!(w(i) > 0.0)) r.fail(name, "every weight must be positive");
  }
  return w;
}

PointingGainSet loadGainSet(const ParamReader& r) {
  PointingGainSet g;
  g.kp_Nm = r.positive("kp_nm");
  g.kd_Nms = r.positive("kd_nms");
  g.max_torque_Nm = r.positive("max_torque_nm");
  return g;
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

ControlParams loadControlParams(const ParamReader& control) {
  ControlParams p;
  const ParamReader d = control.sub("detumble");
  p.detumble.k_w1_Nms = d.positive("coarse_gain_nms") * axisWeights(d, "coarse_axis_weights");
  p.detumble.coarse_cutoff_rad_s = d.nonNegative("coarse_cutoff_rad_s");
  p.detumble.k_w2_Nms = d.positive("fine_gain_nms") * axisWeights(d, "fine_axis_weights");
  p.detumble.fine_cutoff_rad_s = d.nonNegative("fine_cutoff_rad_s");

  const ParamReader pt = control.sub("pointing");
  p.pointing.jets = loadGainSet(pt.sub("jets"));
  p.pointing.wheels = loadGainSet(pt.sub("wheels"));
  p.pointing.dead_zone_Nm = pt.nonNegative("dead_zone_nm");
  return p;
}

PointingGains makePointingGains(const PointingParams& params, ActuatorConfig config,
                                const Mat3& inertia_B) {
  const bool jets = config == ActuatorConfig::kJets;
  const PointingGainSet& s = jets ? params.jets : params.wheels;
  const std::string set = jets ? "pointing/jets/" : "pointing/wheels/";
  requirePositive(s.kp_Nm, set + "kp_nm");
  requirePositive(s.kd_Nms, set + "kd_nms");
  requirePositive(s.max_torque_Nm, set + "max_torque_nm");
  if (!(params.dead_zone_Nm >= 0.0) || !std::isfinite(params.dead_zone_Nm)) {
    throw std::invalid_argument("pointing/dead_zone_nm must be finite and non-negative");
  }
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
