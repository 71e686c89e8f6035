// Unit tests of attitude determination: Wahba by SVD (report eqs. 32-33 as fixed by
// docs/model.md), gyro propagation and the extended state observer (report eq. 35).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/random.h"
#include "cubesat_adcs/core/fsw/estimator.h"
#include "cubesat_adcs/core/fsw/wahba.h"
#include "cubesat_adcs/core/plant/gyro.h"
#include "cubesat_adcs/core/plant/star_tracker.h"

namespace adcs {
namespace {

// docs/model.md "Spacecraft": I = diag(1/30, 1/15, 13/150) kg m^2.
const Mat3 kInertia = Vec3(1.0 / 30.0, 1.0 / 15.0, 13.0 / 150.0).asDiagonal();
// docs/model.md "Attitude determination": k_a = 0.05, k_b = 0.005, w_i = 1/3.
constexpr double kKa = 0.05;
constexpr double kKb = 0.005;
constexpr double kEarthRadius_m = 6378137.0;  // R = 6378.137 km, docs/model.md "Orbit"
constexpr double kTick_s = 0.1;          // 10 Hz flight-software tick (gyro and star tracker rate)
const Vec3 kR_N_m(6878137.0, 0.0, 0.0);  // a point of the docs/model.md orbit [m]

// config/estimator.yaml and config/sensors.yaml, flattened.
MapParamSource configSource() {
  MapParamSource s;
  s.set("estimator/k_a_1_s", kKa);
  s.set("estimator/k_b_nm_rad", kKb);
  s.set("estimator/wahba_weights", std::vector<double>(3, 1.0 / 3.0));
  // These tests are of the report's estimator (Wahba + gyro propagation); the MEKF has its
  // own (test_mekf, test_mekf_mission). The MEKF keys are config/estimator.yaml's.
  s.set("estimator/type", std::string("wahba"));
  s.set("estimator/mekf/initial_attitude_sigma_deg", 1.0);
  s.set("estimator/mekf/initial_bias_sigma_deg_h", 20.0);
  s.set("estimator/mekf/gate_probability", 0.9999);
  s.set("estimator/mekf/change_consecutive_rejections", 3.0);
  s.set("estimator/mekf/change_window_samples", 50.0);
  s.set("estimator/mekf/change_window_probability", 0.999999);
  s.set("estimator/mekf/change_bias_sigma_deg_s", 0.1);
  s.set("estimator/mekf/change_attitude_sigma_deg", 0.1146);
  s.set("sensors/gyro/sample_rate_hz", 10.0);
  s.set("sensors/gyro/arw_deg_sqrt_h", 0.15);
  s.set("sensors/gyro/rrw_deg_h_sqrt_h", 0.3);
  s.set("sensors/gyro/initial_bias_deg_h", std::vector<double>{1.0, 1.0, 1.0});
  s.set("sensors/star_tracker/rate_hz", 10.0);
  s.set("sensors/star_tracker/stars_per_sample", 3.0);
  s.set("sensors/star_tracker/fov_deg", 20.0);
  s.set("sensors/star_tracker/accuracy_deg", 0.0027778);
  s.set("sensors/star_tracker/a_b_s", std::vector<double>{0, 1, 0, -1, 0, 0, 0, 0, 1});
  s.set("sensors/star_tracker/sun_exclusion_half_angle_deg", 10.0);
  s.set("sensors/star_tracker/earth_limb_exclusion", false);
  s.set("sensors/star_tracker/earth_limb_margin_deg", 10.0);
  return s;
}

EstimatorParams defaultEstimator() {
  const MapParamSource s = configSource();
  return loadEstimatorParams(ParamReader(s, "estimator"));
}
GyroParams defaultGyro() {
  const MapParamSource s = configSource();
  return loadGyroParams(ParamReader(s, "sensors"));
}
StarTrackerParams defaultStarTracker() {
  const MapParamSource s = configSource();
  return loadStarTrackerParams(ParamReader(s, "sensors"), kEarthRadius_m);
}

Mat3 randomRotation(NormalSource& n) {
  const double w = n.normal(), x = n.normal(), y = n.normal(), z = n.normal();
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

Vec3 randomUnit(NormalSource& n) {
  const double x = n.normal(), y = n.normal(), z = n.normal();
  return Vec3(x, y, z).normalized();
}

// Rotation angle of A_a A_b^T, from its skew part and trace (accurate at small angles).
double errorAngle(const Mat3& A_a, const Mat3& A_b) {
  const Mat3 E = A_a * A_b.transpose();
  const Vec3 v(E(1, 2) - E(2, 1), E(2, 0) - E(0, 2), E(0, 1) - E(1, 0));
  return std::atan2(0.5 * v.norm(), 0.5 * (E.trace() - 1.0));
}

// Small error rotation vector of A_est against A_true: A_est A_true^T = I - [dtheta x].
Vec3 errorVector(const Mat3& A_est, const Mat3& A_true) {
  const Mat3 E = A_est * A_true.transpose();
  return 0.5 * Vec3(E(1, 2) - E(2, 1), E(2, 0) - E(0, 2), E(0, 1) - E(1, 0));
}

Mat3 skewOf(const Vec3& a) {
  Mat3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

std::vector<double> equalWeights(int n) { return std::vector<double>(n, 1.0 / n); }

std::vector<Vec3> toVector(const std::array<Vec3, kStarsPerSample>& a) {
  return std::vector<Vec3>(a.begin(), a.end());
}

// ------------------------------------------------------------------------- Wahba

TEST(Wahba, RecoversRandomAttitudesFromNoiselessVectors) {
  NormalSource rnd(makeGenerator(1, "test"));
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Mat3 A = randomRotation(rnd);
    std::vector<Vec3> v, s;
    for (int i = 0; i < 3; ++i) {
      v.push_back(randomUnit(rnd));
      s.push_back(A * v.back());
    }
    worst = std::max(worst, (solveWahba(s, v, equalWeights(3)) - A).cwiseAbs().maxCoeff());
  }
  // Exact data: the optimum is A itself (zero loss), recovered to rounding.
  EXPECT_LE(worst, 1e-12) << worst;
}

TEST(Wahba, RecoversAttitudeFromNoiselessStarTrackerGeometry) {
  // Stars within the 10 deg half-angle FOV make B ill-conditioned: its two small singular
  // values are ~ sin^2 alpha. Perturbation theory of the polar factor bounds the error by
  // |dB| / (s_2 + s_3) with |dB| a few ulps from rounding the inputs, so each case must meet
  // 16 eps / (s_2 + s_3) and almost all (the well-spread ones) 1e-12.
  StarTrackerParams p = defaultStarTracker();
  p.sigma_rad = 0.0;
  StarTrackerModel st(p, 2);
  NormalSource rnd(makeGenerator(2, "test"));
  constexpr int kN = 2000;
  int below_1e12 = 0;
  for (int k = 0; k < kN; ++k) {
    const Mat3 A = randomRotation(rnd);
    const StarTrackerMeasurement m = st.measure(A, A.transpose() * Vec3(0, 1, 0), kR_N_m);
    ASSERT_TRUE(m.valid);
    const std::vector<Vec3> s = toVector(m.s_B), v = toVector(m.v_N);
    const Vec3 S =
        Eigen::JacobiSVD<Mat3>(attitudeProfileMatrix(s, v, equalWeights(3))).singularValues();
    const double err = (solveWahba(s, v, equalWeights(3)) - A).cwiseAbs().maxCoeff();
    EXPECT_LE(err, 16.0 * std::numeric_limits<double>::epsilon() / (S(1) + S(2))) << k;
    if (err <= 1e-12) ++below_1e12;
  }
  EXPECT_GE(below_1e12, kN * 995 / 1000);
}

TEST(Wahba, NoisyStarTrackerErrorMatchesPredictedCovariance) {
  const StarTrackerParams p = defaultStarTracker();
  StarTrackerModel st(p, 3);
  NormalSource rnd(makeGenerator(3, "test"));
  const double sigma = p.sigma_rad;  // 0.0027778 deg = 10 arcsec per axis (report table 5)
  constexpr int kN = 3000;
  double sum_mahalanobis = 0.0, sum_cross2 = 0.0, sum_cross2_pred = 0.0;
  for (int k = 0; k < kN; ++k) {
    const Mat3 A = randomRotation(rnd);
    const StarTrackerMeasurement m = st.measure(A, A.transpose() * Vec3(0, 1, 0), kR_N_m);
    const Mat3 A_est = solveWahba(toVector(m.s_B), toVector(m.v_N), equalWeights(3));
    // Each star error is phi x v with phi ~ N(0, sigma^2 I), covariance sigma^2 (I - s s^T):
    // Shuster's QUEST measurement model, for which the equal-weight Wahba solution has the
    // error covariance P = sigma^2 [sum_i (I - s_i s_i^T)]^-1 (BODY axes).
    Mat3 F = Mat3::Zero();
    for (const Vec3& s : m.s_B) F += Mat3::Identity() - s * s.transpose();
    const Mat3 P = sigma * sigma * F.inverse();
    const Vec3 e = errorVector(A_est, A);
    sum_mahalanobis += e.dot(P.inverse() * e);
    // Cross-boresight axes (BODY x and z; the boresight is -y): P ~ sigma^2 / 3 each.
    sum_cross2 += e.x() * e.x() + e.z() * e.z();
    sum_cross2_pred += P(0, 0) + P(2, 2);
  }
  // e^T P^-1 e is chi^2 with 3 degrees of freedom: mean 3, and the mean of 3000 draws has a
  // standard deviation sqrt(6 / 3000) = 0.045.
  EXPECT_NEAR(sum_mahalanobis / kN, 3.0, 0.3);
  const double cross_rms = std::sqrt(sum_cross2 / (2.0 * kN));
  const double cross_pred = std::sqrt(sum_cross2_pred / (2.0 * kN));
  EXPECT_NEAR(cross_rms / cross_pred, 1.0, 0.1);
  // Geometry: three stars on the boresight b would give F = 3 (I - b b^T) and a
  // cross-boresight error of sigma / sqrt(3) = 5.8 arcsec per axis; the stars up to 10 deg
  // off the boresight couple it to the poorly observed roll (rms sigma / sqrt(sum sin^2
  // alpha_i), about 1 arcmin), which raises it by some 20 %: check within 35 %.
  EXPECT_NEAR(cross_rms / (sigma / std::sqrt(3.0)), 1.0, 0.35);
  std::printf("cross-boresight rms %.2f arcsec (predicted %.2f)\n", cross_rms * kRadToDeg * 3600.0,
              cross_pred * kRadToDeg * 3600.0);
}

TEST(Wahba, ReflectionCaseGivesProperRotation) {
  // B = R1 diag(3, 2, -1) R2^T: the SVD has S = (3, 2, 1) and det(U) det(V) = -1, so the
  // plain U V^T is a reflection. The proper maximiser of tr(A^T B) is R1 R2^T (B = U S V^T
  // with U = R1, V = R2 diag(1,1,-1): A = U diag(1,1,-1) V^T = R1 R2^T).
  const Mat3 R1 = Eigen::AngleAxisd(0.4, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const Mat3 R2 = Eigen::AngleAxisd(-2.1, Vec3(0.2, 1, 3).normalized()).toRotationMatrix();
  const Mat3 B = R1 * Vec3(3.0, 2.0, -1.0).asDiagonal() * R2.transpose();
  const Eigen::JacobiSVD<Mat3> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  ASSERT_NEAR((svd.matrixU() * svd.matrixV().transpose()).determinant(), -1.0, 1e-12);
  const Mat3 A = attitudeFromProfileMatrix(B);
  EXPECT_NEAR(A.determinant(), 1.0, 1e-12);
  EXPECT_LE((A * A.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((A - R1 * R2.transpose()).cwiseAbs().maxCoeff(), 1e-12);

  // From vectors: mirrored measurements s_i = -v_i with weights 3, 2, 1 give B =
  // -diag(3,2,1); the best rotation is diag(-1,-1,1) (tr(A^T B) = 4, the maximum over SO(3)).
  const std::vector<Vec3> v = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  const std::vector<Vec3> s = {-Vec3::UnitX(), -Vec3::UnitY(), -Vec3::UnitZ()};
  const Mat3 A2 = solveWahba(s, v, {3.0, 2.0, 1.0});
  EXPECT_LE((A2 - Mat3(Vec3(-1.0, -1.0, 1.0).asDiagonal())).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Wahba, GeneralWeights) {
  // Two inconsistent pairs: v1 = x -> s1 = x, v2 = y -> s2 rotated 0.01 rad about x from y.
  // Any rotation fits one pair exactly and misses the other by its share of the conflict
  // (no rotation maps x->x and y->s2 with s2 . x = 0.01); with weights (1e6, 1) the solution
  // maps v1 onto s1 to ~1e-8 rad.
  const std::vector<Vec3> v = {Vec3::UnitX(), Vec3::UnitY()};
  const Vec3 s2 = Vec3(0.01, 1.0, 0.0).normalized();
  const std::vector<Vec3> s = {Vec3::UnitX(), s2};
  const Mat3 A_heavy1 = solveWahba(s, v, {1e6, 1.0});
  const Mat3 A_heavy2 = solveWahba(s, v, {1.0, 1e6});
  EXPECT_LE((A_heavy1 * v[0] - s[0]).norm(), 1e-7);
  EXPECT_GT((A_heavy1 * v[1] - s[1]).norm(), 0.009);
  EXPECT_LE((A_heavy2 * v[1] - s[1]).norm(), 1e-7);
  // Equal weights split the 0.01 rad conflict in halves (symmetry of the two pairs).
  const Mat3 A_eq = solveWahba(s, v, {1.0, 1.0});
  EXPECT_NEAR((A_eq * v[0] - s[0]).norm(), (A_eq * v[1] - s[1]).norm(), 1e-9);
  // Only ratios of the weights matter, and the vectors are normalised.
  EXPECT_LE((solveWahba({7.0 * s[0], s[1]}, v, {7.0, 7.0}) - A_eq).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Wahba, RejectsDegenerateGeometryAndBadInput) {
  const Vec3 a(1, 0, 0), b(0, 1, 0);
  const std::vector<double> w2 = equalWeights(2), w3 = equalWeights(3);
  EXPECT_THROW(solveWahba({a, a}, {b, b}, w2), std::invalid_argument);  // parallel
  EXPECT_THROW(solveWahba({a, -a, 2.0 * a}, {a, b, a}, w3), std::invalid_argument);
  EXPECT_THROW(solveWahba({a, b}, {b, -b}, w2), std::invalid_argument);         // v parallel
  EXPECT_THROW(solveWahba({a}, {a}, {1.0}), std::invalid_argument);             // one pair
  EXPECT_THROW(solveWahba({a, b}, {a, b}, w3), std::invalid_argument);          // sizes
  EXPECT_THROW(solveWahba({a, b}, {a, b}, {1.0, 0.0}), std::invalid_argument);  // weight
  EXPECT_THROW(solveWahba({a, Vec3::Zero()}, {a, b}, w2), std::invalid_argument);
  EXPECT_THROW(solveWahba({a, Vec3(std::nan(""), 0, 0)}, {a, b}, w2), std::invalid_argument);
  EXPECT_THROW(attitudeFromProfileMatrix(a * b.transpose()), std::invalid_argument);  // rank 1
  EXPECT_THROW(attitudeFromProfileMatrix(Mat3::Zero()), std::invalid_argument);
  EXPECT_NO_THROW(solveWahba({a, b}, {a, b}, w2));
}

// --------------------------------------------------------------------- estimator

// One star fix of attitude A from a noiseless star tracker.
StarTrackerMeasurement noiselessFix(const Mat3& A, std::uint64_t seed) {
  StarTrackerParams p = defaultStarTracker();
  p.sigma_rad = 0.0;
  StarTrackerModel st(p, seed);
  return st.measure(A, A.transpose() * Vec3(0, 1, 0), kR_N_m);
}

TEST(Estimator, NoAttitudeBeforeFirstFixAndObserverInitialisation) {
  AttitudeEstimator est(defaultEstimator(), kInertia);
  const Vec3 w0(0.2, -0.15, -0.19);
  AttitudeEstimate e = est.update(0.0, kTick_s, w0, nullptr, Vec3::Zero());
  EXPECT_FALSE(e.attitude_valid);
  EXPECT_EQ(e.attitude_source, AttitudeSource::NONE);
  EXPECT_EQ(e.time_since_fix_s, std::numeric_limits<double>::infinity());
  EXPECT_EQ(e.omega_BN_B, w0);  // w_est(0) = first gyro sample
  EXPECT_EQ(e.d_est_B, Vec3::Zero());
  StarTrackerMeasurement blinded = noiselessFix(Mat3::Identity(), 1);
  blinded.valid = false;
  e = est.update(0.1, kTick_s, w0, &blinded, Vec3::Zero());
  EXPECT_EQ(e.attitude_source, AttitudeSource::NONE);
  const Mat3 A = Eigen::AngleAxisd(0.3, Vec3(0, 0, 1)).toRotationMatrix();
  const StarTrackerMeasurement fix = noiselessFix(A, 2);
  e = est.update(0.2, kTick_s, w0, &fix, Vec3::Zero());
  EXPECT_EQ(e.attitude_source, AttitudeSource::STAR_TRACKER);
  EXPECT_TRUE(e.attitude_valid);
  EXPECT_EQ(e.time_since_fix_s, 0.0);
  EXPECT_LE((e.A_BN - A).cwiseAbs().maxCoeff(), 1e-12);
  e = est.update(0.3, kTick_s, w0, nullptr, Vec3::Zero());
  EXPECT_EQ(e.attitude_source, AttitudeSource::GYRO_PROPAGATION);
  EXPECT_NEAR(e.time_since_fix_s, 0.1, 1e-15);
  est.reset();
  EXPECT_FALSE(est.initialized());
  e = est.update(5.0, kTick_s, -w0, nullptr, Vec3::Zero());
  EXPECT_EQ(e.attitude_source, AttitudeSource::NONE);
  EXPECT_EQ(e.omega_BN_B, -w0);
}

TEST(Estimator, ConstantRatePropagationMatchesClosedForm) {
  const Mat3 A0 = Eigen::AngleAxisd(1.0, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  const Vec3 w(0.05, -0.03, 0.02);  // [rad/s], about 3.5 deg/s
  AttitudeEstimator est(defaultEstimator(), kInertia);
  const StarTrackerMeasurement fix = noiselessFix(A0, 3);
  est.update(0.0, kTick_s, w, &fix, Vec3::Zero());
  constexpr int kSteps = 1000;  // T = 100 s, 6.2 rad of rotation
  AttitudeEstimate e;
  for (int k = 1; k <= kSteps; ++k) e = est.update(k * kTick_s, kTick_s, w, nullptr, Vec3::Zero());
  const double T = kSteps * kTick_s;
  // dA/dt = -[w x] A with constant w: A(T) = exp(-[w x] T) A0 (closed form), evaluated two
  // independent ways: the axis-angle rotation by -|w| T about w, and Eigen's matrix
  // exponential of the skew matrix.
  const Mat3 A_aa = Eigen::AngleAxisd(-w.norm() * T, w.normalized()).toRotationMatrix() * A0;
  const Mat3 A_exp = Mat3(-skewOf(w) * T).exp() * A0;
  EXPECT_LE((A_aa - A_exp).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((e.A_BN - A_aa).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(e.A_BN.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(e.time_since_fix_s, T, 1e-9);
}

TEST(Estimator, SwitchesToGyroDuringSunBlindingWithinGyroErrorBudget) {
  // Truth: constant rate w (so A_true(t) = exp(-[w x] t) A0 exactly), real gyro and star
  // tracker at 10 Hz; the Sun sits on the boresight for t in [20, 80) s (a 60 s gap).
  const Vec3 w = Vec3(0.5, -1.0, 0.3) * kDegToRad;
  const Mat3 A0 = Eigen::AngleAxisd(0.8, Vec3(-1, 2, 1).normalized()).toRotationMatrix();
  const GyroParams gp = defaultGyro();
  GyroModel gyro(gp, 42);
  StarTrackerModel st(defaultStarTracker(), 42);
  AttitudeEstimator est(defaultEstimator(), kInertia);
  const double gap_start = 20.0, gap_end = 80.0;
  double fix_error = 0.0, worst_margin = std::numeric_limits<double>::infinity();
  double worst_after = 0.0, gap_end_error = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * kTick_s;
    const Mat3 A_true = Eigen::AngleAxisd(-w.norm() * t, w.normalized()).toRotationMatrix() * A0;
    const Vec3 bore_N = A_true.transpose() * st.boresight_B();
    const bool blinded = t >= gap_start - 1e-9 && t < gap_end - 1e-9;
    const StarTrackerMeasurement m = st.measure(A_true, blinded ? bore_N : -bore_N, kR_N_m);
    ASSERT_EQ(m.valid, !blinded) << t;
    const AttitudeEstimate e = est.update(t, kTick_s, gyro.sample(w), &m, Vec3::Zero());
    const double err = errorAngle(e.A_BN, A_true);
    if (!blinded) {
      EXPECT_EQ(e.attitude_source, AttitudeSource::STAR_TRACKER) << t;
      if (t < gap_start) fix_error = err;
      if (t >= gap_end) {
        // Back on the star tracker the error is the snapshot Wahba error again: chi^2 with
        // 3 degrees of freedom against its covariance sigma^2 [sum (I - s s^T)]^-1 (see
        // NoisyStarTrackerErrorMatchesPredictedCovariance); P(chi^2_3 > 25) = 1.6e-5.
        Mat3 F = Mat3::Zero();
        for (const Vec3& s : m.s_B) F += Mat3::Identity() - s * s.transpose();
        const double sigma = st.params().sigma_rad;
        const Vec3 dtheta = errorVector(e.A_BN, A_true);
        worst_after = std::max(worst_after, dtheta.dot(F * dtheta) / (sigma * sigma));
      }
      continue;
    }
    EXPECT_EQ(e.attitude_source, AttitudeSource::GYRO_PROPAGATION) << t;
    const double tau = t - (gap_start - kTick_s);  // time since the last fix
    EXPECT_NEAR(e.time_since_fix_s, tau, 1e-9);
    // Error budget over tau (triangle inequality on rotation angles): the last fix error,
    // plus the integrated gyro error: the bias |b| tau (|b(0)| = sqrt(3) deg/h, plus its
    // random walk, 5 sigma of RRW tau^1.5 / sqrt(3) per axis) and the white noise (angle
    // random walk, 5 sigma of ARW sqrt(tau) per axis, three axes).
    const double bound =
        fix_error + gp.initial_bias_rad_s.norm() * tau +
        5.0 * std::sqrt(3.0) * gp.rrw_rad_s_sqrt_s * std::pow(tau, 1.5) / std::sqrt(3.0) +
        5.0 * std::sqrt(3.0) * gp.arw_rad_sqrt_s * std::sqrt(tau);
    EXPECT_LE(err, bound) << t;
    worst_margin = std::min(worst_margin, bound - err);
    gap_end_error = err;
  }
  EXPECT_LE(worst_after, 25.0);
  // The 60 s gap costs ~0.03 deg of bias drift (|b| 60 s = 0.029 deg) plus the ARW
  // (0.0025 deg/sqrt(s) sqrt(60 s) = 0.019 deg per axis): the error must have grown.
  EXPECT_GT(gap_end_error, fix_error);
  std::printf(
      "fix error %.5f deg, gap end error %.5f deg (bound margin %.5f deg), "
      "max chi^2 after %.1f\n",
      fix_error * kRadToDeg, gap_end_error * kRadToDeg, worst_margin * kRadToDeg, worst_after);
}

TEST(Estimator, DegenerateValidSampleFallsBackToPropagation) {
  AttitudeEstimator est(defaultEstimator(), kInertia);
  const StarTrackerMeasurement fix = noiselessFix(Mat3::Identity(), 4);
  est.update(0.0, kTick_s, Vec3::Zero(), &fix, Vec3::Zero());
  StarTrackerMeasurement bad = fix;
  bad.s_B.fill(Vec3::UnitX());  // all stars parallel: Wahba rejects it
  const AttitudeEstimate e = est.update(0.1, kTick_s, Vec3::Zero(), &bad, Vec3::Zero());
  EXPECT_EQ(e.attitude_source, AttitudeSource::GYRO_PROPAGATION);
  EXPECT_EQ(est.rejectedFixCount(), 1u);
  EXPECT_LE((e.A_BN - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

// Rigid-body truth for the observer test: I w' = -w x I w + d + T_p (Euler's equations),
// RK4 with 10 ms steps: the rates are ~0.01 rad/s, so the local error (w h)^5 ~ 1e-20 is
// far below the 1 % criterion.
Vec3 eulerStep(const Vec3& w, const Vec3& torque, double dt) {
  const Mat3 I_inv = Vec3(30.0, 15.0, 150.0 / 13.0).asDiagonal();  // kInertia^-1
  auto f = [&](const Vec3& x) -> Vec3 { return I_inv * (-x.cross(kInertia * x) + torque); };
  constexpr int kSub = 10;
  const double h = dt / kSub;
  Vec3 x = w;
  for (int i = 0; i < kSub; ++i) {
    const Vec3 k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(Estimator, ObserverConvergesOnConstantDisturbance) {
  // Linearised ESO error per principal axis i (e = w - w_est, delta = d - d_est):
  // e' = delta / J_i - k_a e, delta' = -k_b e, so s^2 + k_a s + k_b / J_i = 0:
  // omega_n = sqrt(k_b / J_i) = 0.387, 0.274, 0.240 rad/s, zeta = k_a / (2 omega_n) =
  // 0.065, 0.091, 0.104, and the envelope decays as exp(-k_a t / 2): time constant
  // 2 / k_a = 40 s. From |delta(0)| = |d| to 1 % takes about 40 s * ln(100) = 184 s.
  const Vec3 d(2e-6, -3e-6, 1.5e-6);  // [N m], the size of the orbit's perturbations
  const double c = 1e-3;              // [N m s] damping T_p = -c w_est on the estimate
  AttitudeEstimator est(defaultEstimator(), kInertia);
  Vec3 w(0.01, -0.005, 0.008);
  Vec3 T_p = Vec3::Zero();
  double worst_settled = 0.0, env_early = 0.0, env_late = 0.0;
  AttitudeEstimate e = est.update(0.0, kTick_s, w, nullptr, T_p);
  for (int k = 1; k <= 5000; ++k) {  // 500 s
    const double t = k * kTick_s;
    w = eulerStep(w, d + T_p, kTick_s);           // plant over the last tick, T_p held
    e = est.update(t, kTick_s, w, nullptr, T_p);  // noiseless gyro, delivered T_p
    T_p = -c * e.omega_BN_B;                      // next tick's actuator torque
    const double err = (e.d_est_B - d).norm();
    if (t >= 100.0 && t < 140.0) env_early = std::max(env_early, err);
    if (t >= 200.0 && t < 240.0) env_late = std::max(env_late, err);
    if (t >= 300.0) worst_settled = std::max(worst_settled, err);
  }
  // T_p is non-zero (it balances d at the end), so ignoring it or its sign would bias d_est.
  EXPECT_GT(T_p.norm(), 0.5 * d.norm());
  EXPECT_LE(worst_settled, 0.01 * d.norm()) << worst_settled / d.norm();
  EXPECT_LE((e.omega_BN_B - w).norm(), 1e-6);
  // Envelope ratio over 100 s: exp(-100 k_a / 2) = 0.082 (within a factor 2).
  const double ratio = env_late / env_early;
  EXPECT_GT(ratio, 0.041);
  EXPECT_LT(ratio, 0.164);
  std::printf("settled |d_est - d| / |d| = %.2e, envelope ratio %.3f\n", worst_settled / d.norm(),
              ratio);
}

TEST(Estimator, RejectsNonFiniteInputsWithoutChangingState) {
  AttitudeEstimator a(defaultEstimator(), kInertia), b(defaultEstimator(), kInertia);
  const Mat3 A = Eigen::AngleAxisd(0.5, Vec3(0, 1, 0)).toRotationMatrix();
  const StarTrackerMeasurement fix = noiselessFix(A, 5);
  const Vec3 w(0.01, 0.02, 0.03), T(1e-4, 0.0, -1e-4);
  a.update(0.0, kTick_s, w, &fix, T);
  b.update(0.0, kTick_s, w, &fix, T);
  a.update(0.1, kTick_s, w, nullptr, T);
  b.update(0.1, kTick_s, w, nullptr, T);
  const double nan = std::nan("");
  StarTrackerMeasurement bad_star = fix;
  bad_star.s_B[1] = Vec3(nan, 0, 0);
  const auto expectRejected = [&](auto f, const std::string& field) {
    try {
      f();
      ADD_FAILURE() << "expected std::invalid_argument naming " << field;
    } catch (const std::invalid_argument& ex) {
      EXPECT_NE(std::string(ex.what()).find(field), std::string::npos) << ex.what();
    }
  };
  expectRejected([&] { a.update(0.2, kTick_s, Vec3(nan, 0, 0), nullptr, T); }, "omega_gyro_B");
  expectRejected(
      [&] {
        a.update(0.2, kTick_s, w, nullptr, Vec3(0, 0, std::numeric_limits<double>::infinity()));
      },
      "T_p_B");
  expectRejected([&] { a.update(nan, kTick_s, w, nullptr, T); }, "t_s");
  expectRejected([&] { a.update(0.2, std::numeric_limits<double>::infinity(), w, nullptr, T); },
                 "dt_s");
  expectRejected([&] { a.update(0.2, -0.1, w, nullptr, T); }, "dt_s");
  expectRejected([&] { a.update(0.05, kTick_s, w, nullptr, T); }, "t_s");
  expectRejected([&] { a.update(0.2, kTick_s, w, &bad_star, T); }, "st.s_B[1]");
  // State unchanged: a and b agree exactly, now and after further identical ticks.
  for (int k = 2; k < 5; ++k) {
    const AttitudeEstimate ea = a.update(0.1 * k, kTick_s, w, nullptr, T);
    const AttitudeEstimate eb = b.update(0.1 * k, kTick_s, w, nullptr, T);
    EXPECT_EQ(ea.A_BN, eb.A_BN);
    EXPECT_EQ(ea.omega_BN_B, eb.omega_BN_B);
    EXPECT_EQ(ea.d_est_B, eb.d_est_B);
    EXPECT_EQ(ea.omega_gyro_B, eb.omega_gyro_B);
    EXPECT_EQ(ea.attitude_source, eb.attitude_source);
    EXPECT_EQ(ea.time_since_fix_s, eb.time_since_fix_s);
  }
}

TEST(Estimator, RejectsInvalidParameters) {
  EstimatorParams p = defaultEstimator();
  EXPECT_DOUBLE_EQ(p.k_a_1_s, kKa);
  EXPECT_DOUBLE_EQ(p.k_b_Nm_rad, kKb);
  EXPECT_DOUBLE_EQ(p.wahba_weights[2], 1.0 / 3.0);
  p.k_a_1_s = 0.0;
  EXPECT_THROW(AttitudeEstimator(p, kInertia), std::invalid_argument);
  p = defaultEstimator();
  p.wahba_weights[0] = -1.0;
  EXPECT_THROW(AttitudeEstimator(p, kInertia), std::invalid_argument);
  Mat3 asym = kInertia;
  asym(0, 1) = 1e-3;
  EXPECT_THROW(AttitudeEstimator(defaultEstimator(), asym), std::invalid_argument);
  EXPECT_THROW(AttitudeEstimator(defaultEstimator(), -kInertia), std::invalid_argument);

  MapParamSource s = configSource();
  s.set("estimator/k_b_nm_rad", -1.0);
  try {
    loadEstimatorParams(ParamReader(s, "estimator"));
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("estimator/k_b_nm_rad"), std::string::npos);
  }
  s = configSource();
  s.set("estimator/wahba_weights", std::vector<double>{1.0, 1.0});
  EXPECT_THROW(loadEstimatorParams(ParamReader(s, "estimator")), ConfigError);
}

}  // namespace
}  // namespace adcs
