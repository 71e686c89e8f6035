// Multiplicative extended Kalman filter (MEKF) for attitude and gyro bias from a rate gyro and
// a three-star tracker (Markley & Crassidis, "Fundamentals of Spacecraft Attitude Determination
// and Control", 2014, sections 6.2.4 and 6.3; Crassidis & Junkins, "Optimal Estimation of
// Dynamic Systems", MEKF with gyro bias).
//
// State: the reference attitude A_BN (DCM, ECI -> BODY) and the gyro bias estimate b (BODY,
// rad/s), with the 6x6 covariance of the error x = [dtheta; db]. Convention: the true attitude is
// A_true = exp(-[dtheta x]) A_BN ~ (I - [dtheta x]) A_BN (dtheta a BODY rotation vector [rad]),
// the true bias is b + db. Gyro model omega_gyro = omega + b + n_v, b_dot = n_u, so that
// dtheta_dot = -[w x] dtheta - db - n_v with w = omega_gyro - b.
//
// Star measurement (QUEST/Shuster model): s_B = A_true v_N plus isotropic tangential noise of
// 1-sigma star_sigma_rad per axis; each star contributes the 2-D residual in the plane normal to
// the predicted direction b = A_BN v_N, with H = E^T [b x] (E: 2 unit vectors normal to b).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Stars of one sample: measured unit directions s_B (BODY) or catalogue directions v_N (ECI).
using StarSet = std::array<Vec3, kStarsPerSample>;

/// The longest window of the bias-change detector (MekfParams::change_window_samples).
inline constexpr int kMaxChangeWindowSamples = 10000;

/// MEKF tuning, SI units. The defaults are the project's sensors (config/sensors.yaml: STIM300
/// ARW 0.15 deg/sqrt(h), RRW 0.3 deg/h/sqrt(h); Terma T1 10 arcsec per axis).
struct MekfParams {
  /// Gyro angle random walk sigma_v [rad/sqrt(s)], >= 0.
  double gyro_arw_rad_sqrt_s = 0.15 * kDegToRad / 60.0;
  /// Gyro rate random walk sigma_u, drives the bias [rad/s/sqrt(s)], >= 0.
  double gyro_rrw_rad_s_sqrt_s = 0.3 * kDegToRad / 3600.0 / 60.0;
  /// Tangential 1-sigma per axis of each measured star direction [rad], > 0.
  double star_sigma_rad = 0.0027778 * kDegToRad;
  /// P0 attitude 1-sigma per BODY axis for initialize(A, b) [rad], > 0.
  double initial_attitude_sigma_rad = 1.0 * kDegToRad;
  /// P0 bias 1-sigma per BODY axis for initialize(A, b) [rad/s], > 0.
  double initial_bias_sigma_rad_s = 20.0 * kDegToRad / 3600.0;
  /// Chi-square (6 dof) probability of the per-sample NIS gate [-], in (0, 1).
  double gate_probability = 0.9999;
  /// Bias-change detector, path 1: this many consecutive gated samples mean a change, not an
  /// outlier [-], >= 2.
  int change_consecutive_rejections = 3;
  /// Path 2: length of the sliding window of accepted-sample NIS values [samples], [1, 10000].
  int change_window_samples = 50;
  /// Chi-square (6 N dof) probability of the bound on the window's NIS sum [-], in (0, 1).
  double change_window_probability = 1.0 - 1e-6;
  /// Bias 1-sigma added per BODY axis on a detected change [rad/s], > 0 (2x the 0.05 deg/s step);
  /// raised to |dtheta| / (time since the last accepted update) when the triggering sample shows
  /// an attitude error dtheta.
  double change_bias_sigma_rad_s = 0.1 * kDegToRad;
  /// Attitude 1-sigma added per BODY axis on a detected change [rad], >= 0 (drift the detector
  /// lets build up: 0.1 deg/s over ~1 s); raised to |dtheta| likewise.
  double change_attitude_sigma_rad = 2e-3;
};

/// Every field's bounds; the tuning's keys under estimator/mekf (the noise densities have none:
/// OnboardConfig copies them from the sensor datasheets, sensor_params.h).
const ParamTable<MekfParams>& mekfParamTable();

/// Throws std::invalid_argument naming the field ("MekfParams.<field>: ...") if a value is out
/// of its range in mekfParamTable or not finite.
void validate(const MekfParams& params);

class Mekf {
 public:
  /// Validates params (see validate()) and precomputes the chi-square bounds.
  explicit Mekf(const MekfParams& params = MekfParams());

  /// Start from A_BN (a rotation, ECI -> BODY) and bias_B_rad_s (BODY [rad/s]) with the diagonal
  /// P0 = diag(attitude_sigma_rad^2 I, bias_sigma_rad_s^2 I). Counters and the change detector are
  /// cleared. Throws std::invalid_argument naming the argument, state unchanged, on a non-rotation
  /// or non-finite input or a non-positive sigma.
  void initialize(const Mat3& A_BN, const Vec3& bias_B_rad_s, double attitude_sigma_rad,
                  double bias_sigma_rad_s);
  /// Same with params' initial_attitude_sigma_rad and initial_bias_sigma_rad_s.
  void initialize(const Mat3& A_BN, const Vec3& bias_B_rad_s);
  bool initialized() const { return initialized_; }
  /// Forget the estimate, the counters and the detector: initialize() is needed again.
  void reset();

  /// Propagate over dt_s [s] >= 0 with the gyro rate omega_gyro_B_rad_s (BODY [rad/s]) held over
  /// the interval: A <- Phi(omega - b, dt) A, P <- Phi P Phi^T + Q. dt_s = 0 is a no-op. Throws
  /// std::logic_error before initialize(), std::invalid_argument (state unchanged) on non-finite
  /// inputs or negative dt_s.
  void propagate(const Vec3& omega_gyro_B_rad_s, double dt_s);

  /// One star-tracker sample: measured s_B (BODY) and catalogue v_N (ECI) unit vectors, pairwise.
  /// Returns true if accepted (Joseph-form batch update, then multiplicative reset), false if
  /// the NIS exceeded the gate (estimate and covariance unchanged, counted). A change detection
  /// inflates the covariance (see MekfParams) and re-gates the sample. Throws std::logic_error
  /// before initialize(), std::invalid_argument (filter untouched) on a non-finite vector or one
  /// whose norm is not 1 within 1e-6.
  bool update(const StarSet& s_B, const StarSet& v_N);

  const Mat3& A_BN() const { return A_BN_; }      ///< attitude estimate, ECI -> BODY
  const Vec3& bias_B() const { return bias_B_; }  ///< gyro bias estimate, BODY [rad/s]
  const Mat6& covariance() const { return P_; }   ///< of [dtheta_B rad; db_B rad/s]
  Mat3 attitudeCovariance() const { return P_.topLeftCorner<3, 3>(); }  ///< BODY [rad^2]
  Mat3 biasCovariance() const { return P_.bottomRightCorner<3, 3>(); }  ///< BODY [(rad/s)^2]

  std::uint64_t acceptedUpdates() const { return accepted_; }
  std::uint64_t rejectedUpdates() const { return rejected_; }  ///< gated samples
  std::uint64_t biasChangeEvents() const { return changes_; }  ///< detected bias changes
  /// NIS of the latest sample against the covariance it was gated with (after an inflation if
  /// that sample triggered one) [-]; 0 before the first sample.
  double lastNis() const { return last_nis_; }
  double gateBound() const { return gate_bound_; }  ///< chi-square 6-dof NIS bound [-]
  /// Mean NIS of the accepted samples in the window (0 when empty) and its bound [-]; the bound
  /// applies once the window is full.
  double windowMeanNis() const;
  double windowMeanBound() const { return window_sum_bound_ / params_.change_window_samples; }
  int windowFill() const { return window_fill_; }  ///< samples in the window [-]
  int consecutiveRejections() const { return consecutive_rejections_; }
  double timeSinceAcceptedUpdate_s() const { return time_since_update_s_; }  ///< [s]
  const MekfParams& params() const { return params_; }

 private:
  /// One star sample's information F and score g about the attitude error, and r^T R^-1 r.
  struct StarInformation {
    Mat3 F = Mat3::Zero();
    Vec3 g = Vec3::Zero();
    double rr = 0.0;
  };
  StarInformation starInformation(const StarSet& s_B, const StarSet& v_N) const;
  /// The sample's NIS under the current covariance; *M = (I + F P_aa)^-1 for the correction.
  double gatedNis(const StarInformation& info, Mat3* M) const;
  /// The Joseph-form covariance update and the multiplicative reset of attitude and bias.
  void correct(const StarInformation& info, const Mat3& M);
  void requireInitialized(const char* what) const;
  /// Inflate P for a detected bias change and clear the detector; dtheta_rad is the attitude error
  /// shown by the triggering sample (zero if none).
  void absorbChange(const Vec3& dtheta_rad);
  void pushWindow(double nis);

  MekfParams params_;
  double gate_bound_;        ///< chi-square (6 dof) bound on one sample's NIS [-]
  double window_sum_bound_;  ///< chi-square (6 N dof) bound on the window's NIS sum [-]

  bool initialized_ = false;
  Mat3 A_BN_ = Mat3::Identity();
  Vec3 bias_B_ = Vec3::Zero();
  Mat6 P_ = Mat6::Zero();

  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t changes_ = 0;
  double last_nis_ = 0.0;
  int consecutive_rejections_ = 0;
  double time_since_update_s_ = 0.0;  ///< propagated time since the last accepted update [s]
  std::vector<double> window_;        ///< ring buffer of accepted NIS values [-]
  int window_next_ = 0;               ///< next slot of window_
  int window_fill_ = 0;               ///< filled slots of window_
  double window_sum_ = 0.0;           ///< sum of the filled slots [-]
};

/// Quantile of the chi-square distribution with an even number dof of degrees of freedom, from
/// the exact Poisson-sum CDF. Throws std::invalid_argument unless 0 < probability < 1 and dof is
/// even and positive.
double chiSquareQuantile(double probability, int dof);

/// Steady state of the single-axis attitude/bias Kalman filter with discrete angle measurements
/// every dt (Farrenkopf 1978; Markley & Crassidis section 6.2.4).
struct FarrenkopfSigmas {
  double attitude_pre_rad = 0.0;   ///< propagated (pre-update) attitude 1-sigma [rad]
  double attitude_post_rad = 0.0;  ///< post-update attitude 1-sigma [rad]
  double bias_pre_rad_s = 0.0;     ///< pre-update bias 1-sigma [rad/s]
  double bias_post_rad_s = 0.0;    ///< post-update bias 1-sigma [rad/s]
};

/// sigma_n_rad: angle measurement noise [rad] > 0; sigma_v: ARW [rad/sqrt(s)] >= 0; sigma_u: RRW
/// [rad/s/sqrt(s)] >= 0; dt_s: measurement interval [s] > 0. Throws std::invalid_argument naming
/// the argument.
FarrenkopfSigmas farrenkopfSteadyState(double sigma_n_rad, double sigma_v_rad_sqrt_s,
                                       double sigma_u_rad_s_sqrt_s, double dt_s);

/// Fisher information of one sample about the attitude error, sum_i (I - s_i s_i^T) / sigma^2
/// (BODY [1/rad^2]); its inverse is the attitude covariance of a single-sample fix.
Mat3 starAttitudeInformation(const StarSet& s_B, double star_sigma_rad);

/// Equivalent per-axis angle noise of one sample of n stars drawn with off-boresight angle
/// alpha ~ U[0, fov_half_angle] and uniform azimuth, from the expected information per axis
/// (feed it to farrenkopfSteadyState as sigma_n).
struct StarAxisNoise {
  double cross_boresight_rad = 0.0;  ///< sigma / sqrt(n (1 - E[sin^2 alpha] / 2)) ~ sigma/sqrt(n)
  double about_boresight_rad = 0.0;  ///< sigma / sqrt(n E[sin^2 alpha])
};
StarAxisNoise expectedStarAxisNoise(double star_sigma_rad, double fov_half_angle_rad,
                                    int stars = kStarsPerSample);

}  // namespace adcs
