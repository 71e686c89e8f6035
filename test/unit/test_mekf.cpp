// Unit tests of the MEKF (include/cubesat_adcs/core/fsw/mekf.h): covariance of one update,
// bias estimation over an orbit, covariance health over a long run with a star gap, Farrenkopf's
// steady state, innovation gating, absorption of a gyro bias step, input validation, the
// estimator's health (EstimatorStage::health) and speed.
// The truth comes from the project's own sensor models (GyroModel, StarTrackerModel).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/random.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/fsw/mekf.h"
#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "cubesat_adcs/core/fsw/stages.h"
#include "cubesat_adcs/core/plant/gyro.h"
#include "cubesat_adcs/core/plant/star_tracker.h"

namespace adcs {
namespace {

// Project numbers, config/sensors.yaml.
constexpr double kDt_s = 0.1;                                 // gyro and star tracker at 10 Hz
constexpr double kDegPerHour = kDegToRad / kSecondsPerHour;   // 1 deg/h [rad/s]
constexpr double kArcsec = kDegToRad / 3600.0;                // [rad]
const double kArw = 0.15 * kDegToRad / 60.0;                  // 0.15 deg/sqrt(h) [rad/sqrt(s)]
const double kRrw = 0.3 * kDegPerHour / 60.0;                 // 0.3 deg/h/sqrt(h) [rad/s/sqrt(s)]
const double kStarSigma = 0.0027778 * kDegToRad;              // accuracy_deg, 10 arcsec [rad]
const double kFovHalf = 10.0 * kDegToRad;                     // fov_deg 20 / 2
const Vec3 kInitialBias = Vec3::Constant(1.0 * kDegPerHour);  // initial_bias_deg_h
const Vec3 kSun_N(0.0, 0.0, 1.0);                             // never blinds: exclusion angle 0
const Vec3 kR_N_m(6878137.0, 0.0, 0.0);                       // a point of the orbit [m]
const Vec3 kOmega_B(0.4e-3, -1.1e-3, 0.3e-3);  // constant body rate, about orbit rate [rad/s]

Mat3 sensorToBody() {  // a_b_s: boresight sensor +x = body -y
  Mat3 A;
  A << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  return A;
}

GyroParams gyroParams(const Vec3& bias0) { return GyroParams{10.0, kArw, kRrw, bias0}; }

StarTrackerParams trackerParams() {
  StarTrackerParams p;
  p.rate_hz = 10.0;
  p.fov_half_angle_rad = kFovHalf;
  p.sigma_rad = kStarSigma;
  p.A_BS = sensorToBody();
  p.sun_exclusion_half_angle_rad = 0.0;
  p.earth_limb_margin_rad = 0.0;
  p.earth_radius_m = 6378137.0;
  return p;
}

/// The attitude error dtheta of the filter's convention, A_true = exp(-[dtheta x]) A_est.
Vec3 attitudeError(const Mat3& A_true, const Mat3& A_est) {
  const Mat3 E = A_true * A_est.transpose();
  return 0.5 * Vec3(E(1, 2) - E(2, 1), E(2, 0) - E(0, 2), E(0, 1) - E(1, 0));
}

Mat3 randomRotation(NormalSource& n) {
  const double w = n.normal(), x = n.normal(), y = n.normal(), z = n.normal();
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

Mat3 randomAttitude(std::uint64_t seed) {
  NormalSource n(makeGenerator(seed, "test_mekf_attitude"));
  return randomRotation(n);
}

/// Truth: constant body rate, the project's gyro and star tracker.
struct Sim {
  Sim(std::uint64_t seed, const Vec3& omega_B, const Vec3& bias0)
      : A_true(randomAttitude(seed)),
        omega_B(omega_B),
        gyro(gyroParams(bias0), seed),
        tracker(trackerParams(), seed) {}
  /// Gyro sample for the coming interval, then the truth advances one tick.
  Vec3 tick() {
    const Vec3 g = gyro.sample(omega_B);
    A_true = propagateDcm(A_true, omega_B, kDt_s);
    t_s += kDt_s;
    return g;
  }
  StarTrackerMeasurement stars() { return tracker.measure(A_true, kSun_N, kR_N_m); }
  Vec3 biasError(const Mekf& f) const { return f.bias_B() - gyro.bias_rad_s(); }

  Mat3 A_true;
  Vec3 omega_B;
  GyroModel gyro;
  StarTrackerModel tracker;
  double t_s = 0.0;
};

/// Filter started 0.3 deg per axis off the truth with a zero bias estimate.
Mekf startedFilter(const Sim& sim, const MekfParams& params = MekfParams()) {
  Mekf f(params);
  f.initialize(propagateDcm(sim.A_true, Vec3::Constant(0.3 * kDegToRad), 1.0), Vec3::Zero());
  return f;
}

bool isSpd(const Mat6& P) {
  return (P - P.transpose()).cwiseAbs().maxCoeff() == 0.0 && P.llt().info() == Eigen::Success;
}

// 1. One update from a large P0 with zero process noise and a known bias: the linear update
// gives P+ = (P0^-1 + F)^-1 with F = sum_i (I - s s^T) / sigma^2 (Shuster's QUEST covariance),
// i.e. F^-1 to within |P0^-1 F^-1| ~ 1e-7 for sigma0 = 1 rad. The Monte Carlo sample covariance of
// the error, whitened by F, must be I within 5 standard errors (sqrt(2/N) diagonal, 1/sqrt(N)
// off-diagonal).
TEST(Mekf, SingleUpdateCovarianceIsInverseFisherInformation) {
  MekfParams p;
  p.gyro_arw_rad_sqrt_s = 0.0;
  p.gyro_rrw_rad_s_sqrt_s = 0.0;
  NormalSource n(makeGenerator(1, "test_mekf_static"));
  const Mat3 A_true = randomRotation(n);
  StarSet s_true, v_N;
  for (int i = 0; i < kStarsPerSample; ++i) {  // eq. (9) geometry: alpha ~ U[0, 10 deg]
    const double alpha = kFovHalf * n.uniform(), beta = kTwoPi * n.uniform();
    const Vec3 v_S(std::cos(alpha), -std::sin(alpha) * std::cos(beta),
                   std::sin(alpha) * std::sin(beta));
    s_true[i] = sensorToBody() * v_S;
    v_N[i] = A_true.transpose() * s_true[i];
  }
  const Mat3 F = starAttitudeInformation(s_true, kStarSigma);
  const Mat3 L = F.llt().matrixL();  // F = L L^T: cov(L^T dtheta) = I if cov(dtheta) = F^-1
  auto measure = [&]() {
    StarSet s;
    for (int i = 0; i < kStarsPerSample; ++i) {
      const Vec3 theta(kStarSigma * n.normal(), kStarSigma * n.normal(), kStarSigma * n.normal());
      s[i] = ((Mat3::Identity() - skew(theta)) * s_true[i]).normalized();
    }
    return s;
  };

  Mekf f(p);
  f.initialize(A_true, Vec3::Zero(), 1.0, 1e-12);
  ASSERT_TRUE(f.update(measure(), v_N));
  const Mat3 whitened = L.transpose() * f.attitudeCovariance() * L;
  std::printf("[static] |L^T P L - I| = %.2e (F^-1 sigmas %.2f %.2f %.2f arcsec)\n",
              (whitened - Mat3::Identity()).norm(), std::sqrt(F.inverse()(0, 0)) / kArcsec,
              std::sqrt(F.inverse()(1, 1)) / kArcsec, std::sqrt(F.inverse()(2, 2)) / kArcsec);
  EXPECT_LT((whitened - Mat3::Identity()).norm(), 1e-6);

  constexpr int kRuns = 4000;
  Mat3 C = Mat3::Zero();
  for (int k = 0; k < kRuns; ++k) {
    f.initialize(A_true, Vec3::Zero(), 1.0, 1e-12);
    ASSERT_TRUE(f.update(measure(), v_N));
    const Vec3 e = L.transpose() * attitudeError(A_true, f.A_BN());
    C += e * e.transpose() / kRuns;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double tol = 5.0 * (i == j ? std::sqrt(2.0 / kRuns) : std::sqrt(1.0 / kRuns));
      EXPECT_NEAR(C(i, j), i == j ? 1.0 : 0.0, tol) << i << "," << j;
    }
  }
}

// 2. One orbit (5677 s, 56770 ticks) at a constant rate with the project's noise. The bias must
// end within 0.5 deg/h per axis (the steady-state bias sigma is sqrt(sigma_u sigma_v) = 0.21
// deg/h, so this is ~2.4 sigma) and within 3 sigma of the filter; the attitude error must be inside
// 3 sigma of P on >= 99 % of the ticks (99.7 % if consistent); the mean NIS of accepted samples
// must be 6 (chi-square with 6 dof; +-0.4 is > 20 standard errors); the RMS error per axis of the
// second half must match the Farrenkopf post-update sigma of expectedStarAxisNoise (body y =
// boresight) to 20 %.
void runOrbit(double bias_deg_h, std::uint64_t seed) {
  Sim sim(seed, kOmega_B, Vec3::Constant(bias_deg_h * kDegPerHour));
  Mekf f = startedFilter(sim);
  constexpr int kTicks = 56770;
  int inside[3] = {0, 0, 0};
  Vec3 sum_e2 = Vec3::Zero(), sum_var = Vec3::Zero();
  double sum_nis = 0.0;
  int n_half = 0;
  for (int k = 0; k < kTicks; ++k) {
    f.propagate(sim.tick(), kDt_s);
    const StarTrackerMeasurement m = sim.stars();
    if (f.update(m.s_B, m.v_N)) sum_nis += f.lastNis();
    const Vec3 e = attitudeError(sim.A_true, f.A_BN());
    const Vec3 var = f.attitudeCovariance().diagonal();
    for (int i = 0; i < 3; ++i) inside[i] += std::abs(e(i)) < 3.0 * std::sqrt(var(i));
    if (k >= kTicks / 2) {
      sum_e2 += e.cwiseProduct(e);
      sum_var += var;
      ++n_half;
    }
  }
  const Vec3 b_err = sim.biasError(f);
  const Vec3 b_sigma = f.biasCovariance().diagonal().cwiseSqrt();
  const StarAxisNoise noise = expectedStarAxisNoise(kStarSigma, kFovHalf);
  const FarrenkopfSigmas cross =
      farrenkopfSteadyState(noise.cross_boresight_rad, kArw, kRrw, kDt_s);
  const FarrenkopfSigmas bore = farrenkopfSteadyState(noise.about_boresight_rad, kArw, kRrw, kDt_s);
  const Vec3 predicted(cross.attitude_post_rad, bore.attitude_post_rad, cross.attitude_post_rad);
  const Vec3 rms = (sum_e2 / n_half).cwiseSqrt();
  const Vec3 filter_sigma = (sum_var / n_half).cwiseSqrt();
  std::printf(
      "[orbit %4.1f deg/h] bias err [deg/h] %+.3f %+.3f %+.3f, filter 1-sigma %.3f %.3f %.3f"
      " (Farrenkopf %.3f)\n",
      bias_deg_h, b_err.x() / kDegPerHour, b_err.y() / kDegPerHour, b_err.z() / kDegPerHour,
      b_sigma.x() / kDegPerHour, b_sigma.y() / kDegPerHour, b_sigma.z() / kDegPerHour,
      cross.bias_post_rad_s / kDegPerHour);
  std::printf(
      "[orbit %4.1f deg/h] attitude RMS [arcsec] x %.2f y %.2f z %.2f; filter sigma %.2f "
      "%.2f %.2f; Farrenkopf %.2f %.2f %.2f; mean NIS %.3f; inside 3 sigma %.4f %.4f %.4f\n",
      bias_deg_h, rms.x() / kArcsec, rms.y() / kArcsec, rms.z() / kArcsec,
      filter_sigma.x() / kArcsec, filter_sigma.y() / kArcsec, filter_sigma.z() / kArcsec,
      predicted.x() / kArcsec, predicted.y() / kArcsec, predicted.z() / kArcsec,
      sum_nis / f.acceptedUpdates(), inside[0] / double(kTicks), inside[1] / double(kTicks),
      inside[2] / double(kTicks));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(b_err(i)), 0.5 * kDegPerHour) << "axis " << i;
    EXPECT_LT(std::abs(b_err(i)), 3.0 * b_sigma(i)) << "axis " << i;
    EXPECT_GT(inside[i], 0.99 * kTicks) << "axis " << i;
    EXPECT_NEAR(rms(i) / predicted(i), 1.0, 0.2) << "axis " << i;
    EXPECT_NEAR(filter_sigma(i) / predicted(i), 1.0, 0.2) << "axis " << i;
  }
  EXPECT_NEAR(sum_nis / f.acceptedUpdates(), 6.0, 0.4);
  // Good samples fail the 0.9999 gate 1e-4 of the time: 5.7 per orbit expected, P(> 20) < 1e-5.
  std::printf("[orbit %4.1f deg/h] gated samples %llu of %d\n", bias_deg_h,
              static_cast<unsigned long long>(f.rejectedUpdates()), kTicks);
  EXPECT_LE(f.rejectedUpdates(), 20u);
  EXPECT_EQ(f.biasChangeEvents(), 0u);
}

TEST(Mekf, OrbitWithProjectBiasConverges) { runOrbit(1.0, 11); }
TEST(Mekf, OrbitWithTenTimesTheBiasConverges) { runOrbit(10.0, 12); }

// 3. 1e5 ticks (10000 s) with a 300 s star gap: P stays exactly symmetric and positive definite
// and A a rotation to 1e-12 on every tick; during the gap the attitude variance grows on every tick
// (Q > 0); the first sample after the gap is accepted and puts the estimate on the truth to within
// 3x the single-sample fix sigma sqrt(diag F^-1) (no overshoot beyond the measurement noise), with
// no change event.
TEST(Mekf, CovarianceStaysPositiveDefiniteThroughAStarGap) {
  Sim sim(21, kOmega_B, kInitialBias);
  Mekf f = startedFilter(sim);
  constexpr int kTicks = 100000, kGapStart = 50000, kGapEnd = 53000;
  double last_trace = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    f.propagate(sim.tick(), kDt_s);
    ASSERT_TRUE(isSpd(f.covariance())) << "tick " << k;
    const double trace = f.attitudeCovariance().trace();
    if (k > kGapStart && k < kGapEnd) {
      ASSERT_GT(trace, last_trace) << "tick " << k;
    }
    last_trace = trace;
    const StarTrackerMeasurement m = sim.stars();
    if (k >= kGapStart && k < kGapEnd) continue;
    const Vec3 e_before = attitudeError(sim.A_true, f.A_BN());
    const bool accepted = f.update(m.s_B, m.v_N);
    ASSERT_TRUE(isSpd(f.covariance())) << "tick " << k;
    ASSERT_TRUE(isRotation(f.A_BN(), 1e-12)) << "tick " << k;
    if (k == kGapEnd) {
      ASSERT_TRUE(accepted);
      const Vec3 e_after = attitudeError(sim.A_true, f.A_BN());
      const Vec3 fix_sigma =
          starAttitudeInformation(m.s_B, kStarSigma).inverse().diagonal().cwiseSqrt();
      std::printf(
          "[gap] error before the first sample [arcsec] %.1f %.1f %.1f, after %.2f %.2f "
          "%.2f (fix sigma %.2f %.2f %.2f), gap sigma %.1f arcsec\n",
          e_before.x() / kArcsec, e_before.y() / kArcsec, e_before.z() / kArcsec,
          e_after.x() / kArcsec, e_after.y() / kArcsec, e_after.z() / kArcsec,
          fix_sigma.x() / kArcsec, fix_sigma.y() / kArcsec, fix_sigma.z() / kArcsec,
          std::sqrt(last_trace / 3.0) / kArcsec);
      for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(e_after(i)), 3.0 * fix_sigma(i)) << i;
    }
    if (k == kGapEnd + 600) {  // 60 s later: back inside 3 sigma of the filter
      const Vec3 e = attitudeError(sim.A_true, f.A_BN());
      const Vec3 sigma = f.attitudeCovariance().diagonal().cwiseSqrt();
      for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(e(i)), 3.0 * sigma(i)) << i;
    }
  }
  EXPECT_LE(f.rejectedUpdates(), 40u);  // 1e-4 of 97000 samples: 9.7 expected
  EXPECT_EQ(f.biasChangeEvents(), 0u);
}

/// The scalar Riccati iteration of the single-axis filter (Phi = [1 -dt; 0 1], H = [1 0]),
/// Markley & Crassidis section 6.2.4; returns the converged sigmas.
FarrenkopfSigmas scalarRiccati(double sn, double sv, double su, double dt, int steps) {
  Eigen::Matrix2d Phi, Q, P = Eigen::Matrix2d::Identity() * 1e-6, M = P;
  Phi << 1, -dt, 0, 1;
  Q << sv * sv * dt + su * su * dt * dt * dt / 3, -su * su * dt * dt / 2, -su * su * dt * dt / 2,
      su * su * dt;
  for (int k = 0; k < steps; ++k) {
    M = Phi * P * Phi.transpose() + Q;
    const Eigen::Vector2d K = M.col(0) / (M(0, 0) + sn * sn);
    P = M - K * M.row(0);
  }
  return {std::sqrt(M(0, 0)), std::sqrt(P(0, 0)), std::sqrt(M(1, 1)), std::sqrt(P(1, 1))};
}

void expectSigmasNear(const FarrenkopfSigmas& a, const FarrenkopfSigmas& b, double rel) {
  EXPECT_NEAR(a.attitude_pre_rad / b.attitude_pre_rad, 1.0, rel);
  EXPECT_NEAR(a.attitude_post_rad / b.attitude_post_rad, 1.0, rel);
  EXPECT_NEAR(a.bias_pre_rad_s / b.bias_pre_rad_s, 1.0, rel);
  EXPECT_NEAR(a.bias_post_rad_s / b.bias_post_rad_s, 1.0, rel);
}

// 4a. The closed form is the fixed point of the scalar Riccati iteration (1e-9 relative after
// 5e5 steps, ~30 bias time constants sigma_v/sigma_u = 1800 s); prints the project's predicted
// sigmas (cross-boresight and about-boresight noise from expectedStarAxisNoise).
TEST(Mekf, FarrenkopfMatchesTheScalarRiccatiIteration) {
  const StarAxisNoise noise = expectedStarAxisNoise(kStarSigma, kFovHalf);
  for (double sn : {noise.cross_boresight_rad, noise.about_boresight_rad}) {
    const FarrenkopfSigmas closed = farrenkopfSteadyState(sn, kArw, kRrw, kDt_s);
    expectSigmasNear(closed, scalarRiccati(sn, kArw, kRrw, kDt_s, 500000), 1e-9);
    std::printf(
        "[Farrenkopf] sigma_n %.2f arcsec: attitude pre %.3f post %.3f arcsec, bias pre "
        "%.4f post %.4f deg/h\n",
        sn / kArcsec, closed.attitude_pre_rad / kArcsec, closed.attitude_post_rad / kArcsec,
        closed.bias_pre_rad_s / kDegPerHour, closed.bias_post_rad_s / kDegPerHour);
  }
  // A strongly bias-driven case (S_u and S_v of order 1), where no small-noise limit applies.
  expectSigmasNear(farrenkopfSteadyState(1e-3, 1e-3, 1e-3, 1.0),
                   scalarRiccati(1e-3, 1e-3, 1e-3, 1.0, 2000), 1e-9);
  // Cross-boresight noise: about star_sigma / sqrt(3); about the boresight: sigma / sqrt(3 E a^2).
  EXPECT_NEAR(noise.cross_boresight_rad, kStarSigma / std::sqrt(3.0), 0.01 * kStarSigma);
  EXPECT_NEAR(noise.about_boresight_rad, kStarSigma / kFovHalf, 0.01 * kStarSigma / kFovHalf);
}

// 4b. The MEKF's own Riccati recursion on a setup with one observable axis set (zero rate, a
// fixed geometry of stars at 5 deg around body z at azimuths 0/120/240 deg, so that F is
// diagonal and each axis is an independent single-axis filter with sigma_n = sigma/sqrt(F_ii))
// converges to the closed form per axis (1e-6 relative). Noises scaled so that sigma_v/sigma_u =
// 100 s and 20000 ticks are 20 time constants.
TEST(Mekf, FilterCovarianceConvergesToFarrenkopfPerAxis) {
  MekfParams p;
  p.gyro_arw_rad_sqrt_s = 1e-4;
  p.gyro_rrw_rad_s_sqrt_s = 1e-6;
  p.star_sigma_rad = 1e-4;
  StarSet s;
  for (int i = 0; i < kStarsPerSample; ++i) {
    const double a = 5.0 * kDegToRad, beta = kTwoPi * i / 3.0;
    s[i] = Vec3(std::sin(a) * std::cos(beta), std::sin(a) * std::sin(beta), std::cos(a));
  }
  const Mat3 F = starAttitudeInformation(s, p.star_sigma_rad);
  ASSERT_LT(std::abs(F(0, 1)) + std::abs(F(0, 2)) + std::abs(F(1, 2)), 1e-9 * F(2, 2));
  Mekf f(p);
  f.initialize(Mat3::Identity(), Vec3::Zero(), 1e-2, 1e-4);
  Mat6 P_pre;
  for (int k = 0; k < 20000; ++k) {
    f.propagate(Vec3::Zero(), kDt_s);
    P_pre = f.covariance();
    ASSERT_TRUE(f.update(s, s));  // noise-free: the covariance does not depend on the data
  }
  for (int i = 0; i < 3; ++i) {
    const double sn = 1.0 / std::sqrt(F(i, i));
    const FarrenkopfSigmas closed =
        farrenkopfSteadyState(sn, p.gyro_arw_rad_sqrt_s, p.gyro_rrw_rad_s_sqrt_s, kDt_s);
    const Mat6& P = f.covariance();
    const FarrenkopfSigmas mekf{std::sqrt(P_pre(i, i)), std::sqrt(P(i, i)),
                                std::sqrt(P_pre(i + 3, i + 3)), std::sqrt(P(i + 3, i + 3))};
    expectSigmasNear(mekf, closed, 1e-6);
  }
}

// 5. Gating. After 60 s of convergence, a sample with one star rotated by 1 deg (NIS ~ (1 deg /
// 10 arcsec)^2 ~ 1e5 >> 27.9, the 6-dof 0.9999 bound) is rejected, counted, and leaves A, b and P
// bit-identical; the next good sample is accepted. Neither this outlier nor two in a row (below
// the 3 consecutive rejections of the change detector) raises a bias-change event.
TEST(Mekf, GateRejectsAnOutlierWithoutDeclaringAChange) {
  Sim sim(31, kOmega_B, kInitialBias);
  Mekf f = startedFilter(sim);
  // Chi-square 6 dof at 0.9999 (tables: 27.86); its exact tail is e^-y (1 + y + y^2/2), y = x/2.
  const double y = 0.5 * f.gateBound();
  EXPECT_NEAR(std::exp(-y) * (1.0 + y + 0.5 * y * y), 1e-4, 1e-12);
  EXPECT_NEAR(f.gateBound(), 27.86, 0.01);
  auto good_tick = [&]() {
    f.propagate(sim.tick(), kDt_s);
    const StarTrackerMeasurement m = sim.stars();
    return f.update(m.s_B, m.v_N);
  };
  for (int k = 0; k < 600; ++k) ASSERT_TRUE(good_tick());
  for (int outliers : {1, 2}) {
    for (int j = 0; j < outliers; ++j) {
      f.propagate(sim.tick(), kDt_s);
      StarTrackerMeasurement m = sim.stars();
      const Vec3 axis = m.s_B[0].cross(Vec3::UnitX()).normalized();
      m.s_B[0] = Eigen::AngleAxisd(1.0 * kDegToRad, axis) * m.s_B[0];
      const Mat3 A = f.A_BN();
      const Vec3 b = f.bias_B();
      const Mat6 P = f.covariance();
      const std::uint64_t rejected = f.rejectedUpdates();
      EXPECT_FALSE(f.update(m.s_B, m.v_N));
      EXPECT_GT(f.lastNis(), 1e4);
      EXPECT_EQ(f.rejectedUpdates(), rejected + 1);
      EXPECT_EQ(f.A_BN(), A);
      EXPECT_EQ(f.bias_B(), b);
      EXPECT_EQ(f.covariance(), P);
    }
    EXPECT_TRUE(good_tick());
    EXPECT_EQ(f.consecutiveRejections(), 0);
    for (int k = 0; k < 200; ++k) ASSERT_TRUE(good_tick());
  }
  EXPECT_EQ(f.rejectedUpdates(), 3u);
  EXPECT_EQ(f.biasChangeEvents(), 0u);
  EXPECT_LT(f.windowMeanNis(), f.windowMeanBound());
}

// 6. A 0.05 deg/s step on body x at t = 100 s, 20 seeds. Statistical limit: after the step only
// post-step data inform the new bias, and with the gyro's angle random walk the best possible
// bias sigma after T seconds is ARW / sqrt(T) = 1.16 deg/h at T = 60 s (0.5 deg/h needs >= 324 s).
// So the checks are: exactly one change event per run, within 2 s of the step; at t = 160 s the
// filter's bias sigma is within 20 % of that bound (it is efficient) and below 1 % of the step (1.8
// deg/h), every error is within 4 filter sigmas and their RMS over runs is 1 +- 0.35 (consistency);
// the fraction of axis-runs within 1 % of the step is >= 0.75 (1.55 sigma: 88 % expected).
TEST(Mekf, AbsorbsAGyroBiasStepWithinSixtySeconds) {
  constexpr int kSeeds = 20;
  const double step = 0.05 * kDegToRad;
  const double bound = 0.01 * step;
  double sum_z2 = 0.0, settle_max = 0.0, settle_sum = 0.0, delay_max = 0.0;
  int within = 0, n_z = 0, settled = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    Sim sim(100 + seed, kOmega_B, kInitialBias);
    Mekf f = startedFilter(sim);
    double settled_at = -1.0;
    double detected_at = -1.0;
    for (int k = 0; k < 1600; ++k) {
      if (k == 1000) sim.gyro.addBiasStep(Vec3(step, 0.0, 0.0));  // t = 100 s
      f.propagate(sim.tick(), kDt_s);
      const StarTrackerMeasurement m = sim.stars();
      f.update(m.s_B, m.v_N);
      if (detected_at < 0.0 && f.biasChangeEvents() > 0) detected_at = sim.t_s - 100.0;
      if (k >= 1000) {
        const bool ok = std::abs(sim.biasError(f).x()) < bound;
        if (!ok) settled_at = -1.0;
        if (ok && settled_at < 0.0) settled_at = sim.t_s - 100.0;
      }
    }
    EXPECT_EQ(f.biasChangeEvents(), 1u) << "seed " << seed;
    EXPECT_GE(detected_at, 0.0) << "seed " << seed;  // not before the step
    delay_max = std::max(delay_max, detected_at);
    const Vec3 e = sim.biasError(f);
    const Vec3 sigma = f.biasCovariance().diagonal().cwiseSqrt();
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(sigma(i) / (kArw / std::sqrt(60.0)), 1.0, 0.2) << "seed " << seed;
      EXPECT_LT(sigma(i), bound);
      EXPECT_LT(std::abs(e(i)), 4.0 * sigma(i)) << "seed " << seed << " axis " << i;
      sum_z2 += (e(i) / sigma(i)) * (e(i) / sigma(i));
      within += std::abs(e(i)) < bound;
      ++n_z;
    }
    if (settled_at >= 0.0) {
      ++settled;
      settle_max = std::max(settle_max, settled_at);
      settle_sum += settled_at;
    }
    if (seed == 0) {
      std::printf(
          "[step] seed 0: events %llu, rejected %llu, bias err at 160 s [deg/h] %+.2f %+.2f "
          "%+.2f, sigma %.2f, stepped axis inside 1 %% from t - 100 = %.1f s\n",
          static_cast<unsigned long long>(f.biasChangeEvents()),
          static_cast<unsigned long long>(f.rejectedUpdates()), e.x() / kDegPerHour,
          e.y() / kDegPerHour, e.z() / kDegPerHour, sigma.x() / kDegPerHour, settled_at);
    }
  }
  const double rms_z = std::sqrt(sum_z2 / n_z);
  std::printf(
      "[step] %d seeds: RMS error/sigma %.2f, axis-runs within 1 %% of the step %d/%d, "
      "stepped axis inside 1 %% for good by 160 s in %d runs, from t - 100 = %.1f s (mean), "
      "%.1f s (max); detection delay <= %.1f s\n",
      kSeeds, rms_z, within, n_z, settled, settle_sum / std::max(settled, 1), settle_max,
      delay_max);
  EXPECT_LT(delay_max, 2.0);
  EXPECT_NEAR(rms_z, 1.0, 0.35);
  EXPECT_GE(within, 0.75 * n_z);
}

// 6b. The detector's two paths on their own. A 1 deg/s step (20x the requirement) is absorbed
// with one event: the triggering sample's own attitude fix scales the inflation. A 0.02 deg/s
// step with the consecutive-rejection path disabled is caught by the window of NIS values.
// Pass: one event, bias error 60 s after the step within 4 filter sigmas on every axis.
void expectStepAbsorbed(double step_rad_s, const MekfParams& params, std::uint64_t seed) {
  Sim sim(seed, kOmega_B, kInitialBias);
  Mekf f = startedFilter(sim, params);
  for (int k = 0; k < 1600; ++k) {
    if (k == 1000) sim.gyro.addBiasStep(Vec3(0.0, 0.0, step_rad_s));
    f.propagate(sim.tick(), kDt_s);
    const StarTrackerMeasurement m = sim.stars();
    f.update(m.s_B, m.v_N);
  }
  const Vec3 e = sim.biasError(f);
  const Vec3 sigma = f.biasCovariance().diagonal().cwiseSqrt();
  std::printf(
      "[step %.2f deg/s] events %llu, rejected %llu, bias err at +60 s %+.2f %+.2f %+.2f "
      "deg/h, sigma %.2f\n",
      step_rad_s * kRadToDeg, static_cast<unsigned long long>(f.biasChangeEvents()),
      static_cast<unsigned long long>(f.rejectedUpdates()), e.x() / kDegPerHour,
      e.y() / kDegPerHour, e.z() / kDegPerHour, sigma.z() / kDegPerHour);
  EXPECT_EQ(f.biasChangeEvents(), 1u);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(e(i)), 4.0 * sigma(i)) << "axis " << i;
}

TEST(Mekf, AbsorbsALargeBiasStepWithOneEvent) {
  expectStepAbsorbed(1.0 * kDegToRad, MekfParams(), 61);
}

TEST(Mekf, WindowPathAloneDetectsAModerateBiasStep) {
  MekfParams p;
  p.change_consecutive_rejections = std::numeric_limits<int>::max();
  expectStepAbsorbed(0.02 * kDegToRad, p, 62);
}

// 7. Parameters out of range throw naming the field; bad inputs throw naming the argument and
// leave the filter bit-identical.
TEST(Mekf, RejectsBadParametersAndInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expectThrowNaming = [](auto&& f, const std::string& name) {
    try {
      f();
      ADD_FAILURE() << "no throw for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  struct Case {
    const char* field;
    void (*set)(MekfParams&);
  };
  const Case cases[] = {
      {"gyro_arw_rad_sqrt_s", [](MekfParams& p) { p.gyro_arw_rad_sqrt_s = -1.0; }},
      {"gyro_rrw_rad_s_sqrt_s", [](MekfParams& p) { p.gyro_rrw_rad_s_sqrt_s = NAN; }},
      {"star_sigma_rad", [](MekfParams& p) { p.star_sigma_rad = 0.0; }},
      {"initial_attitude_sigma_rad", [](MekfParams& p) { p.initial_attitude_sigma_rad = -1.0; }},
      {"initial_bias_sigma_rad_s", [](MekfParams& p) { p.initial_bias_sigma_rad_s = INFINITY; }},
      {"gate_probability", [](MekfParams& p) { p.gate_probability = 1.0; }},
      {"change_consecutive_rejections", [](MekfParams& p) { p.change_consecutive_rejections = 1; }},
      {"change_window_samples", [](MekfParams& p) { p.change_window_samples = 0; }},
      {"change_window_probability", [](MekfParams& p) { p.change_window_probability = 0.0; }},
      {"change_bias_sigma_rad_s", [](MekfParams& p) { p.change_bias_sigma_rad_s = 0.0; }},
      {"change_attitude_sigma_rad", [](MekfParams& p) { p.change_attitude_sigma_rad = NAN; }},
  };
  for (const Case& c : cases) {
    MekfParams p;
    c.set(p);
    expectThrowNaming([&] { Mekf f(p); }, std::string("MekfParams.") + c.field);
  }

  Mekf f;
  EXPECT_FALSE(f.initialized());
  EXPECT_THROW(f.propagate(Vec3::Zero(), kDt_s), std::logic_error);
  Sim sim(41, kOmega_B, kInitialBias);
  f.initialize(sim.A_true, Vec3::Zero());
  ASSERT_TRUE(f.initialized());
  for (int k = 0; k < 20; ++k) {
    f.propagate(sim.tick(), kDt_s);
    const StarTrackerMeasurement m = sim.stars();
    ASSERT_TRUE(f.update(m.s_B, m.v_N));
  }
  const StarTrackerMeasurement good = sim.stars();
  const Mat3 A = f.A_BN();
  const Vec3 b = f.bias_B();
  const Mat6 P = f.covariance();
  const std::uint64_t accepted = f.acceptedUpdates();
  const double nis = f.lastNis();
  expectThrowNaming([&] { f.propagate(Vec3(nan, 0, 0), kDt_s); }, "omega_gyro_B_rad_s");
  expectThrowNaming([&] { f.propagate(Vec3::Zero(), -kDt_s); }, "dt_s");
  expectThrowNaming([&] { f.propagate(Vec3::Zero(), nan); }, "dt_s");
  StarSet bad = good.s_B;
  bad[1].x() = nan;
  expectThrowNaming([&] { f.update(bad, good.v_N); }, "s_B[1]");
  bad = good.v_N;
  bad[2] *= 2.0;
  expectThrowNaming([&] { f.update(good.s_B, bad); }, "v_N[2]");
  expectThrowNaming([&] { f.update(good.s_B, StarSet{}); }, "v_N[0]");
  expectThrowNaming([&] { f.initialize(2.0 * A, b); }, "A_BN");
  expectThrowNaming([&] { f.initialize(A, Vec3(0, nan, 0)); }, "bias_B_rad_s");
  expectThrowNaming([&] { f.initialize(A, b, 0.0, 1e-6); }, "attitude_sigma_rad");
  expectThrowNaming([&] { f.initialize(A, b, 1e-3, -1.0); }, "bias_sigma_rad_s");
  EXPECT_EQ(f.A_BN(), A);
  EXPECT_EQ(f.bias_B(), b);
  EXPECT_EQ(f.covariance(), P);
  EXPECT_EQ(f.acceptedUpdates(), accepted);
  EXPECT_EQ(f.lastNis(), nis);
  // dt = 0 is a no-op.
  f.propagate(Vec3(0.1, 0.2, 0.3), 0.0);
  EXPECT_EQ(f.A_BN(), A);
  EXPECT_EQ(f.covariance(), P);

  expectThrowNaming([] { farrenkopfSteadyState(0.0, 1e-5, 1e-8, 0.1); }, "sigma_n_rad");
  expectThrowNaming([] { farrenkopfSteadyState(1e-5, 1e-5, 1e-8, 0.0); }, "dt_s");
  expectThrowNaming([] { chiSquareQuantile(0.5, 3); }, "dof");
  f.reset();
  EXPECT_FALSE(f.initialized());
  EXPECT_EQ(f.acceptedUpdates(), 0u);
  EXPECT_THROW(f.update(good.s_B, good.v_N), std::logic_error);
}

// 8. Cost of one propagate plus one 3-star update, printed only (no timing assertion). Best of 5
// passes over 20000 recorded ticks (2000 s) of the project's sensors.
TEST(Mekf, CostPerTickIsPrinted) {
  Sim sim(51, kOmega_B, kInitialBias);
  constexpr int kTicks = 20000;
  std::vector<Vec3> gyro(kTicks);
  std::vector<StarTrackerMeasurement> stars(kTicks);
  const Mat3 A0 = sim.A_true;
  for (int k = 0; k < kTicks; ++k) {
    gyro[k] = sim.tick();
    stars[k] = sim.stars();
  }
  double best_us = std::numeric_limits<double>::infinity();
  std::uint64_t accepted = 0;
  for (int pass = 0; pass < 5; ++pass) {
    Mekf f;
    f.initialize(A0, Vec3::Zero());
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kTicks; ++k) {
      f.propagate(gyro[k], kDt_s);
      f.update(stars[k].s_B, stars[k].v_N);
    }
    const auto t1 = std::chrono::steady_clock::now();
    best_us =
        std::min(best_us, std::chrono::duration<double, std::micro>(t1 - t0).count() / kTicks);
    accepted = f.acceptedUpdates();
  }
  std::printf(
      "[cost] propagate + 3-star update: %.3f us per tick (best of 5 x %d ticks, %llu "
      "accepted)\n",
      best_us, kTicks, static_cast<unsigned long long>(accepted));
  EXPECT_GE(accepted, kTicks - 20u);
}

// 9. The estimator's health (EstimatorStage::health, fsw/estimator_health) in the shipped
// configuration's MEKF, fed by the project's sensors. A consistent filter's NIS is chi-square
// with 6 dof (3 stars x 2 tangential residuals): mean 6, standard deviation sqrt(12), so over
// 3000 samples after 60 s of convergence its mean is 6 within 5 standard errors (5 sqrt(12 /
// 3000) = 0.32). The gate is the 0.9999 quantile (27.86, as in 5.). Every tick after the first
// (which initialises the filter) tests its sample. One star rotated by 1 deg (NIS ~ 1e5) is
// rejected: counted once, the attitude propagated for that tick, no bias change.
TEST(Mekf, HealthReportsTheNisAndCountsARejectedOutlier) {
  const OnboardConfig c = loadOnboardConfig(loadConfigDirectory(ADCS_CONFIG_DIR));
  ASSERT_EQ(c.estimator.type, EstimatorType::kMekf);
  ASSERT_EQ(c.star_tracker.sigma_rad, kStarSigma);
  EstimatorStage stage(c);
  EXPECT_EQ(stage.health().nis, 0.0);
  Sim sim(61, kOmega_B, kInitialBias);
  long k = 0;
  auto tick = [&](const StarTrackerMeasurement& m, const Vec3& gyro) {
    stage.update(k++, GyroMeasurement{gyro}, m, Vec3::Zero());
    return stage.health();
  };
  EstimatorHealth h = tick(sim.stars(), sim.gyro.sample(sim.omega_B));
  EXPECT_FALSE(h.star_sample_tested);  // the first fix initialises
  EXPECT_EQ(h.attitude_source, AttitudeSource::STAR_TRACKER);
  EXPECT_NEAR(h.nis_threshold, 27.86, 0.01);
  for (int i = 0; i < 600; ++i) {
    const Vec3 g = sim.tick();
    h = tick(sim.stars(), g);
  }
  double nis_sum = 0.0;
  constexpr int kSamples = 3000;
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 g = sim.tick();
    h = tick(sim.stars(), g);
    ASSERT_TRUE(h.star_sample_tested);
    nis_sum += h.nis;
  }
  EXPECT_NEAR(nis_sum / kSamples, 6.0, 0.32);
  EXPECT_EQ(h.accepted_samples + h.rejected_samples, static_cast<std::uint64_t>(k - 1));
  const std::uint64_t rejected = h.rejected_samples;
  const Vec3 g = sim.tick();
  StarTrackerMeasurement outlier = sim.stars();
  const Vec3 axis = outlier.s_B[0].cross(Vec3::UnitX()).normalized();
  outlier.s_B[0] = Eigen::AngleAxisd(1.0 * kDegToRad, axis) * outlier.s_B[0];
  h = tick(outlier, g);
  EXPECT_TRUE(h.star_sample_tested);
  EXPECT_GT(h.nis, h.nis_threshold);
  EXPECT_EQ(h.rejected_samples, rejected + 1);
  EXPECT_EQ(h.attitude_source, AttitudeSource::GYRO_PROPAGATION);
  EXPECT_EQ(h.bias_change_events, 0u);
  const StatusReport r = stage.report();
  EXPECT_EQ(r.value("rejected star samples"), std::to_string(rejected + 1));
  EXPECT_EQ(r.value("bias changes"), "0");
}

}  // namespace
}  // namespace adcs
