// Flight-side attitude determination (report section 8, docs/model.md
// "Attitude determination"): Wahba solution from a valid star-tracker sample, gyro propagation of
// the last solution otherwise, and the extended state observer of report eq. (35) for the
// body rate and the disturbance torque.
#pragma once

#include <array>
#include <cstdint>

#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"
#include "cubesat_adcs/core/fsw/mekf.h"

namespace adcs {

/// Which attitude determination runs: the report's Wahba solution per star sample with gyro
/// propagation in between, or the multiplicative EKF with gyro-bias estimation (mekf.h).
enum class EstimatorType { kWahba, kMekf };

/// "wahba" | "mekf"; throws std::invalid_argument otherwise.
EstimatorType parseEstimatorType(const std::string& name);
const char* toString(EstimatorType type);

/// Estimator tuning (config/estimator.yaml).
struct EstimatorParams {
  EstimatorType type = EstimatorType::kWahba;
  /// MEKF: noise densities from the on-board sensor datasheets (OnboardConfig), tuning from
  /// estimator/mekf in config/estimator.yaml.
  MekfParams mekf;
  double k_a_1_s = 0.0;                                 ///< ESO rate-innovation gain k_a [1/s], > 0
  double k_b_Nm_rad = 0.0;                              ///< ESO disturbance gain k_b [N m/rad], > 0
  std::array<double, kStarsPerSample> wahba_weights{};  ///< w_i of B = sum w_i s_i v_i^T, > 0
};

/// Where the attitude of an estimate comes from.
enum class AttitudeSource { NONE, STAR_TRACKER, GYRO_PROPAGATION };

/// Output of one estimator tick.
struct AttitudeEstimate {
  double t_s = 0.0;                  ///< time of the estimate [s]
  bool attitude_valid = false;       ///< false until the first star fix
  Mat3 A_BN = Mat3::Identity();      ///< estimated DCM (identity when invalid)
  Vec3 omega_BN_B = Vec3::Zero();    ///< ESO rate estimate w_est, BODY [rad/s]
  Vec3 omega_gyro_B = Vec3::Zero();  ///< last raw gyro sample, BODY [rad/s]
  Vec3 d_est_B = Vec3::Zero();       ///< ESO disturbance estimate, BODY [N m]
  AttitudeSource attitude_source = AttitudeSource::NONE;
  double time_since_fix_s = 0.0;    ///< t_s minus the last star fix; +infinity before any fix
  Vec3 gyro_bias_B = Vec3::Zero();  ///< estimated gyro bias, BODY [rad/s] (MEKF; 0 for Wahba)
  /// Attitude-error covariance, BODY [rad^2] (MEKF); zero when the estimator has none.
  Mat3 attitude_covariance_rad2 = Mat3::Zero();
  /// The momentum residual: the torque the on-board model does not explain, BODY [N m]
  /// (MomentumResidual; fault detection), and the bound of its model error [N m]
  Vec3 torque_residual_B = Vec3::Zero();
  double torque_residual_bound_Nm = 0.0;
};

/// The estimator's health after a tick (fsw/estimator_health, EstimatorStage::health): the
/// MEKF's consistency test of the star-tracker samples and its counters since the start,
/// and where the attitude came from. The MEKF's numbers are zero for the Wahba estimator.
struct EstimatorHealth {
  double t_s = 0.0;  ///< time of the estimate [s]
  EstimatorType type = EstimatorType::kWahba;
  AttitudeSource attitude_source = AttitudeSource::NONE;
  /// This tick's star-tracker sample went through the MEKF's NIS gate (accepted or not).
  bool star_sample_tested = false;
  /// Normalized innovation squared of the latest tested sample, r^T S^-1 r over its 6
  /// residuals (after the covariance inflation of a bias change it triggered) [-]; 0 before
  /// the first. Chi-square with 6 dof, mean 6, for a consistent filter.
  double nis = 0.0;
  double nis_threshold = 0.0;    ///< the gate: a sample with nis above it is rejected [-]
  double window_mean_nis = 0.0;  ///< mean NIS of the accepted samples in the detector's window [-]
  /// ... and its bound (a bias change above it, once the window is full) [-]
  double window_mean_bound = 0.0;
  int window_fill = 0;                   ///< samples in that window [-]
  std::uint64_t accepted_samples = 0;    ///< star samples the MEKF took
  std::uint64_t rejected_samples = 0;    ///< star samples its gate refused
  std::uint64_t bias_change_events = 0;  ///< gyro-bias changes it detected
  std::uint64_t rejected_fixes = 0;      ///< valid samples whose geometry Wahba refused
};

class AttitudeEstimator {
 public:
  /// Throws std::invalid_argument naming the field on non-positive gains or weights, or an
  /// inertia [kg m^2] that is not symmetric positive definite.
  AttitudeEstimator(const EstimatorParams& params, const Mat3& inertia_B_kgm2);

  /// One tick at time t_s, dt_s after the previous one. omega_gyro_B is this tick's gyro
  /// sample, st the star-tracker sample of this tick (nullptr if none), T_p_B the torque the
  /// actuators delivered over the last tick [N m]. The first tick after construction or
  /// reset() initialises w_est = omega_gyro_B, d_est = 0 and ignores dt_s. A valid sample
  /// with degenerate geometry counts as rejected and the attitude is propagated instead.
  /// Throws std::invalid_argument naming the field, with the state unchanged, on non-finite
  /// inputs, negative dt_s or a decreasing t_s.
  AttitudeEstimate update(double t_s, double dt_s, const Vec3& omega_gyro_B,
                          const StarTrackerMeasurement* st, const Vec3& T_p_B);

  /// Forget everything: the next update() initialises again.
  void reset();

  /// Latest estimate (default-constructed before the first update).
  const AttitudeEstimate& estimate() const { return estimate_; }
  bool initialized() const { return initialized_; }
  /// Valid star samples whose geometry Wahba rejected since construction or reset().
  std::uint64_t rejectedFixCount() const { return rejected_fixes_; }
  EstimatorType type() const { return params_.type; }
  /// The MEKF (its counters: gated samples, bias-change events); meaningful for kMekf.
  const Mekf& mekf() const { return mekf_; }
  /// The health after the latest update(); star_sample_tested says whether that update
  /// ran the MEKF's gate.
  EstimatorHealth health(bool star_sample_tested) const;

 private:
  /// RK4 of the ESO over dt with omega_gyro and T_p held.
  void propagateObserver(double dt_s, const Vec3& omega_gyro_B, const Vec3& T_p_B);
  /// Throws std::invalid_argument naming the first invalid input; true if st is a valid sample.
  bool checkInputs(double t_s, double dt_s, const Vec3& omega_gyro_B,
                   const StarTrackerMeasurement* st, const Vec3& T_p_B) const;
  /// The sample's Wahba attitude into *A_fix; false (counted in rejected_fixes_) if degenerate.
  bool wahbaFix(const StarTrackerMeasurement& st, Mat3* A_fix);

  EstimatorParams params_;
  Mat3 inertia_B_;
  Mat3 inertia_inv_B_;
  double rate_scale_1_s_;  ///< fastest linear ESO rate, sets the RK4 sub-step
  double inertia_ratio_;   ///< largest over smallest principal inertia

  /// The MEKF's share of a tick: propagate, update with the valid sample; true if a star
  /// fix was taken (initialisation or an accepted update).
  bool mekfTick(double dt_s, const Vec3& omega_mean_B, const StarTrackerMeasurement* st,
                const Mat3* A_fix);

  Mekf mekf_;
  bool initialized_ = false;
  double last_fix_t_s_ = 0.0;
  std::uint64_t rejected_fixes_ = 0;
  AttitudeEstimate estimate_;
};

/// The observer gains' keys under estimator, units and bounds.
const ParamTable<EstimatorParams>& estimatorParamTable();
/// Every Wahba weight w_i: positive.
inline Bounds wahbaWeightBounds() { return Bounds::positive(); }
/// The gains (estimatorParamTable), the Wahba weights and the MEKF's tuning (validate(const
/// MekfParams&)); throws std::invalid_argument naming the field.
void validate(const EstimatorParams& params);

/// Load "estimator/..." (config/estimator.yaml); the reader is positioned at "estimator".
/// The MEKF's noise densities are left at their defaults (OnboardConfig sets them from the
/// sensor datasheets and validates the whole).
EstimatorParams loadEstimatorParams(const ParamReader& estimator);

}  // namespace adcs
