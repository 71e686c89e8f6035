// Attitude control laws of the flight software (report section 9, docs/model.md "Control").
// Every law returns the commanded control torque T_c_B [N m] in BODY axes; turning it into
// jet openings or wheel torques is the allocator's job.
#pragma once

#include "cubesat_adcs/core/common/actuator_config.h"
#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Gains and cut-offs of the two detumbling phases (report eqs. 34 and 36).
struct DetumbleParams {
  Vec3 k_w1_Nms = Vec3::Zero();      ///< phase-1 rate gains, per BODY axis [N m s]
  double coarse_cutoff_rad_s = 0.0;  ///< phase 1 is off while |w_gyro| is below this [rad/s]
  Vec3 k_w2_Nms = Vec3::Zero();      ///< phase-2 rate gains, per BODY axis [N m s]
  double fine_cutoff_rad_s = 0.0;    ///< phase 2 is off while |w_est| is below this [rad/s]
};

/// Scalar PD gains and bound of the report's pointing law; each is multiplied by
/// [Ix/Iz, Iy/Iz, 1] (see makePointingGains).
struct PointingGainSet {
  double kp_Nm = 0.0;          ///< proportional gain scale [N m / rad]
  double kd_Nms = 0.0;         ///< derivative gain scale [N m s / rad]
  double max_torque_Nm = 0.0;  ///< per-axis torque bound scale [N m]
};

/// Pointing/slew law parameters: one gain set per actuator configuration.
struct PointingParams {
  PointingGainSet jets;       ///< used with ActuatorConfig::kJets
  PointingGainSet wheels;     ///< used with ActuatorConfig::kWheelsAndJets (the wheels point)
  double dead_zone_Nm = 0.0;  ///< T_c is zeroed when |T_c| is below this [N m]
};

/// Everything the control laws need, as loaded from config/control.yaml.
struct ControlParams {
  DetumbleParams detumble;
  PointingParams pointing;
};

/// The keys of "control/detumble/..." (the gains are a scale times per-axis weights, read
/// by the loader; the table bounds their product), of the gain set of one actuator
/// configuration (keys relative to "control": "pointing/jets/kp_nm", ...) and of
/// "control/pointing/...".
const ParamTable<DetumbleParams>& detumbleParamTable();
const ParamTable<PointingGainSet>& pointingGainSetTable(ActuatorConfig config);
const ParamTable<PointingParams>& pointingParamTable();
/// Check every member against the tables; throws std::invalid_argument
/// "DetumbleParams.<member> ...", "PointingGainSet.kp_Nm (key pointing/jets/kp_nm): ...".
void validate(const DetumbleParams& p);
void validate(const PointingParams& p);

/// Load "control/detumble/..." and "control/pointing/..." (config/control.yaml); `control`
/// is positioned at the file's top-level key. Throws ConfigError naming the key.
ControlParams loadControlParams(const ParamReader& control);

/// Per-axis PD gains and bounds for one actuator configuration, in BODY axes.
struct PointingGains {
  Vec3 kp_Nm = Vec3::Zero();          ///< [N m / rad]
  Vec3 kd_Nms = Vec3::Zero();         ///< [N m s / rad]
  Vec3 max_torque_Nm = Vec3::Zero();  ///< |T_c,i| <= max_torque_Nm(i) [N m]
  double dead_zone_Nm = 0.0;          ///< [N m]
};

/// Scale the report's scalar gains by [Ix/Iz, Iy/Iz, 1], with Ix, Iy, Iz the diagonal of
/// inertia_B [kg m^2] (off-diagonal terms do not enter, as in the report). Throws
/// std::invalid_argument naming the parameter when a gain or an inertia is not positive.
PointingGains makePointingGains(const PointingParams& params, ActuatorConfig config,
                                const Mat3& inertia_B);

/// Detumble phase 1 (eq. 34): T_c = -k_w1 .* w_gyro; zero while |w_gyro| < cut-off.
Vec3 detumbleCoarseTorque(const DetumbleParams& params, const Vec3& omega_gyro_B);

/// Detumble phase 2 (eq. 36): T_c = -k_w2 .* w_est - d_est, with the extended state
/// observer's rate and disturbance estimates; zero while |w_est| < cut-off.
Vec3 detumbleFineTorque(const DetumbleParams& params, const Vec3& omega_est_B, const Vec3& d_est_B);

/// SAFE mode rate hold: the phase-2 law (rates driven to zero with the observer's
/// estimates, no attitude needed), with the same cut-off.
Vec3 safeRateHoldTorque(const DetumbleParams& params, const Vec3& omega_est_B, const Vec3& d_est_B);

/// Attitude error vector of eq. (38): alpha = [(a23-a32)/2, (a31-a13)/2, (a12-a21)/2] of
/// A_e = A_BT; for a small rotation phi of BODY relative to TARGET, alpha = phi (BODY axes).
Vec3 attitudeErrorVector(const Mat3& A_e);

/// Output of the pointing law.
struct PointingResult {
  Vec3 T_c_B = Vec3::Zero();        ///< commanded torque, BODY [N m]
  Vec3 alpha = Vec3::Zero();        ///< attitude error vector of eq. (38), BODY [rad]
  double error_angle_rad = 0.0;     ///< rotation angle of A_e [rad]
  Vec3 omega_ref_B = Vec3::Zero();  ///< target angular velocity in BODY axes [rad/s]
};

/// Pointing / slew PD law (eqs. 37-38, docs/model.md fixes). A_e = A_BN_est A_TN^T;
/// T_c,i = -kp_i alpha_i - kd_i (w_i - w_ref_i), with w_ref_B = A_e omega_TN_T: the target
/// frame's angular velocity w.r.t. inertial, given in TARGET axes, rotated into BODY (equal
/// to the report's w_bar when BODY and TARGET are aligned). Each component is clamped to
/// +-max_torque_Nm, then T_c is zeroed when |T_c| < dead_zone_Nm.
PointingResult pointingTorque(const PointingGains& gains, const Mat3& A_BN_est, const Mat3& A_TN,
                              const Vec3& omega_BN_B_est, const Vec3& omega_TN_T);

}  // namespace adcs
