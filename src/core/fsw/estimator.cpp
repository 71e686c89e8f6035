#include "cubesat_adcs/core/fsw/estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/common/spacecraft.h"
#include "cubesat_adcs/core/fsw/wahba.h"

namespace adcs {

namespace {

/// RK4 sub-step bound: h times the fastest ESO rate stays below this (well inside the RK4
/// stability region, |h lambda| < 2.78).
constexpr double kMaxStepRateProduct = 0.2;
/// Upper bound on RK4 sub-steps per tick (reached only for rates far beyond any detumble).
constexpr int kMaxSubsteps = 1000;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("AttitudeEstimator: " + what);
}

void requireFinite(double x, const char* name) {
  if (!std::isfinite(x)) fail(std::string(name) + " must be finite");
}

void requireFinite(const Vec3& x, const std::string& name) {
  if (!x.allFinite()) fail(name + " must be finite");
}

}  // namespace

EstimatorType parseEstimatorType(const std::string& name) {
  if (name == "wahba") return EstimatorType::kWahba;
  if (name == "mekf") return EstimatorType::kMekf;
  throw std::invalid_argument("estimator type: must be 'wahba' or 'mekf', got '" + name + "'");
}

const char* toString(EstimatorType type) { return type == EstimatorType::kMekf ? "mekf" : "wahba"; }

AttitudeEstimator::AttitudeEstimator(const EstimatorParams& params, const Mat3& inertia_B_kgm2)
    : params_(params), inertia_B_(inertia_B_kgm2), mekf_(params.mekf) {
  try {
    validate(params);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  const Vec3 lambda = principalMoments(inertia_B_kgm2, "AttitudeEstimator: inertia_B_kgm2");
  inertia_inv_B_ = inertia_B_kgm2.inverse();
  // Linearised ESO error per principal axis: s^2 + k_a s + k_b / J = 0.
  rate_scale_1_s_ = params.k_a_1_s + std::sqrt(params.k_b_Nm_rad / lambda(0));
  inertia_ratio_ = lambda(2) / lambda(0);
}

void AttitudeEstimator::reset() {
  mekf_.reset();
  initialized_ = false;
  last_fix_t_s_ = 0.0;
  rejected_fixes_ = 0;
  estimate_ = AttitudeEstimate();
}

void AttitudeEstimator::propagateObserver(double dt_s, const Vec3& omega_gyro_B,
                                          const Vec3& T_p_B) {
  const double k_a = params_.k_a_1_s;
  const double k_b = params_.k_b_Nm_rad;
  // docs/model.md eq. (35): w' = I^-1(-w x I w + d + T_p) + k_a (w_g - w), d' = k_b (w_g - w).
  auto f = [&](const Vec3& w, const Vec3& d, Vec3& w_dot, Vec3& d_dot) {
    const Vec3 innovation = omega_gyro_B - w;
    w_dot = inertia_inv_B_ * (-w.cross(inertia_B_ * w) + d + T_p_B) + k_a * innovation;
    d_dot = k_b * innovation;
  };
  Vec3 w = estimate_.omega_BN_B;
  Vec3 d = estimate_.d_est_B;
  const double rate =
      rate_scale_1_s_ + 2.0 * inertia_ratio_ * std::max(w.norm(), omega_gyro_B.norm());
  const double steps = std::ceil(dt_s * rate / kMaxStepRateProduct);
  const int n = steps <= 1.0 ? 1 : (steps < kMaxSubsteps ? static_cast<int>(steps) : kMaxSubsteps);
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) {
    Vec3 kw1, kd1, kw2, kd2, kw3, kd3, kw4, kd4;
    f(w, d, kw1, kd1);
    f(w + 0.5 * h * kw1, d + 0.5 * h * kd1, kw2, kd2);
    f(w + 0.5 * h * kw2, d + 0.5 * h * kd2, kw3, kd3);
    f(w + h * kw3, d + h * kd3, kw4, kd4);
    w += h / 6.0 * (kw1 + 2.0 * kw2 + 2.0 * kw3 + kw4);
    d += h / 6.0 * (kd1 + 2.0 * kd2 + 2.0 * kd3 + kd4);
  }
  estimate_.omega_BN_B = w;
  estimate_.d_est_B = d;
}

bool AttitudeEstimator::checkInputs(double t_s, double dt_s, const Vec3& omega_gyro_B,
                                    const StarTrackerMeasurement* st, const Vec3& T_p_B) const {
  requireFinite(t_s, "t_s");
  requireFinite(dt_s, "dt_s");
  if (dt_s < 0.0) fail("dt_s must not be negative");
  if (initialized_ && t_s < estimate_.t_s) fail("t_s must not decrease");
  requireFinite(omega_gyro_B, "omega_gyro_B");
  requireFinite(T_p_B, "T_p_B");
  const bool star_valid = st != nullptr && st->valid;
  if (star_valid) {
    for (int i = 0; i < kStarsPerSample; ++i) {
      requireFinite(st->v_N[i], "st.v_N[" + std::to_string(i) + "]");
      requireFinite(st->s_B[i], "st.s_B[" + std::to_string(i) + "]");
    }
  }
  return star_valid;
}

bool AttitudeEstimator::wahbaFix(const StarTrackerMeasurement& st, Mat3* A_fix) {
  try {
    *A_fix =
        solveWahba(std::vector<Vec3>(st.s_B.begin(), st.s_B.end()),
                   std::vector<Vec3>(st.v_N.begin(), st.v_N.end()),
                   std::vector<double>(params_.wahba_weights.begin(), params_.wahba_weights.end()));
    return true;
  } catch (const std::invalid_argument&) {
    ++rejected_fixes_;
    return false;
  }
}

AttitudeEstimate AttitudeEstimator::update(double t_s, double dt_s, const Vec3& omega_gyro_B,
                                           const StarTrackerMeasurement* st, const Vec3& T_p_B) {
  // Validate everything before touching the state.
  const bool star_valid = checkInputs(t_s, dt_s, omega_gyro_B, st, T_p_B);
  Mat3 A_fix = Mat3::Identity();
  // Wahba solves every sample; the MEKF needs it only for its first fix.
  const bool have_fix = star_valid &&
                        (params_.type == EstimatorType::kWahba || !mekf_.initialized()) &&
                        wahbaFix(*st, &A_fix);

  const Vec3 omega_gyro_prev_B = estimate_.omega_gyro_B;
  // Trapezoidal rate over the tick: mean of the previous and the current sample.
  const Vec3 omega_mean_B = 0.5 * (omega_gyro_prev_B + omega_gyro_B);
  bool fix_taken = have_fix;
  if (params_.type == EstimatorType::kMekf) {
    fix_taken = mekfTick(initialized_ ? dt_s : 0.0, omega_mean_B, star_valid ? st : nullptr,
                         have_fix ? &A_fix : nullptr);
    if (mekf_.initialized()) {
      estimate_.A_BN = mekf_.A_BN();
      estimate_.attitude_valid = true;
      estimate_.attitude_source =
          fix_taken ? AttitudeSource::STAR_TRACKER : AttitudeSource::GYRO_PROPAGATION;
      estimate_.gyro_bias_B = mekf_.bias_B();
      estimate_.attitude_covariance_rad2 = mekf_.attitudeCovariance();
    }
  } else if (have_fix) {
    estimate_.A_BN = A_fix;
    estimate_.attitude_valid = true;
    estimate_.attitude_source = AttitudeSource::STAR_TRACKER;
  } else if (estimate_.attitude_valid) {
    estimate_.A_BN = orthonormalize(propagateDcm(estimate_.A_BN, omega_mean_B, dt_s));
    estimate_.attitude_source = AttitudeSource::GYRO_PROPAGATION;
  }
  if (fix_taken) last_fix_t_s_ = t_s;

  // The observer runs on the gyro corrected by the bias estimate (zero for Wahba).
  const Vec3 omega_corrected_B = omega_gyro_B - estimate_.gyro_bias_B;
  if (!initialized_) {
    estimate_.omega_BN_B = omega_corrected_B;
    estimate_.d_est_B = Vec3::Zero();
  } else {
    propagateObserver(dt_s, omega_corrected_B, T_p_B);
  }

  estimate_.t_s = t_s;
  estimate_.omega_gyro_B = omega_gyro_B;
  estimate_.time_since_fix_s =
      estimate_.attitude_valid ? t_s - last_fix_t_s_ : std::numeric_limits<double>::infinity();
  initialized_ = true;
  return estimate_;
}

bool AttitudeEstimator::mekfTick(double dt_s, const Vec3& omega_mean_B,
                                 const StarTrackerMeasurement* st, const Mat3* A_fix) {
  if (!mekf_.initialized()) {
    // The first star fix initialises the filter: Wahba attitude, zero bias (the datasheet's
    // bias is a range, not a value), the configured initial covariance.
    if (A_fix == nullptr) return false;
    mekf_.initialize(*A_fix, Vec3::Zero());
    return true;
  }
  mekf_.propagate(omega_mean_B, dt_s);
  if (st == nullptr) return false;
  const StarSet s_B(st->s_B), v_N(st->v_N);
  return mekf_.update(s_B, v_N);
}

EstimatorHealth AttitudeEstimator::health(bool star_sample_tested) const {
  EstimatorHealth h;
  h.t_s = estimate_.t_s;
  h.type = params_.type;
  h.attitude_source = estimate_.attitude_source;
  h.rejected_fixes = rejected_fixes_;
  if (params_.type != EstimatorType::kMekf) return h;
  h.star_sample_tested = star_sample_tested;
  h.nis = mekf_.lastNis();
  h.nis_threshold = mekf_.gateBound();
  h.window_mean_nis = mekf_.windowMeanNis();
  h.window_mean_bound = mekf_.windowMeanBound();
  h.window_fill = mekf_.windowFill();
  h.accepted_samples = mekf_.acceptedUpdates();
  h.rejected_samples = mekf_.rejectedUpdates();
  h.bias_change_events = mekf_.biasChangeEvents();
  return h;
}

const ParamTable<EstimatorParams>& estimatorParamTable() {
  using P = EstimatorParams;
  static const ParamTable<P> table{
      "EstimatorParams",
      {{"k_a_1_s", "k_a_1_s", &P::k_a_1_s, units::si("1/s"), Bounds::positive(),
        "ESO rate-innovation gain k_a"},
       {"k_b_nm_rad", "k_b_Nm_rad", &P::k_b_Nm_rad, units::si("N m/rad"), Bounds::positive(),
        "ESO disturbance gain k_b"}}};
  return table;
}

void validate(const EstimatorParams& p) {
  validateFields(estimatorParamTable(), p);
  const Bounds weight = wahbaWeightBounds();
  for (std::size_t i = 0; i < p.wahba_weights.size(); ++i) {
    if (!weight.contains(p.wahba_weights[i])) {
      throw std::invalid_argument("EstimatorParams.wahba_weights[" + std::to_string(i) +
                                  "]: " + weight.violation(p.wahba_weights[i]));
    }
  }
  validate(p.mekf);
}

EstimatorParams loadEstimatorParams(const ParamReader& estimator) {
  EstimatorParams p;
  try {
    p.type = parseEstimatorType(estimator.choice("type", {"wahba", "mekf"}));
  } catch (const std::invalid_argument& e) {
    estimator.fail("type", e.what());
  }
  loadFields(estimator.sub("mekf"), mekfParamTable(), p.mekf);
  loadFields(estimator, estimatorParamTable(), p);
  const std::vector<double> w = estimator.numbers("wahba_weights", kStarsPerSample);
  checkElements(estimator, "wahba_weights", w, wahbaWeightBounds());
  for (int i = 0; i < kStarsPerSample; ++i) p.wahba_weights[i] = w[i];
  return p;
}

}  // namespace adcs
