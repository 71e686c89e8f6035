// The MEKF in the whole headless mission (issue 14): knowledge near the sensor limit, gyro
// bias estimated, a bias step absorbed, a blackout bridged inside the filter's bounds, and a
// statistically consistent covariance over 50 seeds.
//
// Expected numbers and their sources:
//  - estimation error after convergence (from the first SLEW tick): mean < 0.006 deg, p95 <
//    0.015 deg, and at least 3x better than the report's Wahba estimator on the same seed
//    (issue 14; Wahba measured 0.020 / 0.055 deg);
//  - steady-state sigma per axis from Farrenkopf's closed form (farrenkopfSteadyState, Markley
//    & Crassidis 2014 section 6.2.4) with the expected three-star information
//    (expectedStarAxisNoise): the filter's own sigma must agree with it to 30 %;
//  - bias within 0.5 deg/h of the truth per axis after one orbit (issue 14);
//  - a 0.05 deg/s step absorbed within 60 s (within 1 % of the step, 1.8 deg/h) and the
//    steady Sun-pointing p95 within 10 % of the run without the fault (issue 14);
//  - during a 300 s blackout every axis of the error stays inside 3 sigma;
//  - NEES: the attitude NEES averaged over N = 50 seeds lies in the two-sided 95 % chi-square
//    band [chi2_0.025(3N), chi2_0.975(3N)] / N = [2.342, 3.722] (3 dof; Bar-Shalom, Li and
//    Kirubarajan 2001, section 5.4.2) at most time steps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/fsw/mekf.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/mission/statistics.h"

using namespace adcs;

namespace {

struct Configs {
  PlantConfig plant;
  OnboardConfig onboard;
};

Configs setup(const std::string& estimator, double duration_s, std::uint64_t seed = 1,
              const std::vector<std::string>& faults = {}) {
  MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  cfg.set("estimator/type", estimator);
  cfg.set("mission/faults", faults);
  Configs s{loadPlantConfig(cfg), loadOnboardConfig(cfg)};
  s.plant.mission.duration_s = duration_s;
  s.plant.mission.seed = seed;
  return s;
}

/// Attitude error as the MEKF defines it: A_true = exp(-[e x]) A_est, BODY [rad].
Vec3 attitudeError(const Mat3& A_true, const Mat3& A_est) {
  const Mat3 M = A_true * A_est.transpose();
  return -0.5 * Vec3(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
}

MissionSummary runSummary(const Configs& s, const std::function<void(const TickRecord&)>& f = {}) {
  MissionSimulation sim(s.plant, s.onboard, ActuatorConfig::kWheelsAndJets);
  MissionStatistics stats(sim.orbitPeriod_s(), sim.controlPeriod_s());
  for (long k = 0; k < sim.ticks(); ++k) {
    const TickRecord r = sim.tick();
    stats.add(r);
    if (f) f(r);
  }
  return stats.summary();
}

constexpr double kDegH = kDegToRad / 3600.0;  // 1 deg/h [rad/s]

TEST(MekfMission, KnowledgeNearTheSensorLimitAndTheBiasKnown) {
  const double one_orbit_after_slew = 2560.0 + 5677.0;
  const Configs m = setup("mekf", one_orbit_after_slew);
  Vec3 sigma_sum = Vec3::Zero();
  long sigma_n = 0;
  Vec3 bias_error = Vec3::Zero();
  const MissionSummary mekf = runSummary(m, [&](const TickRecord& r) {
    if (r.t_s > 2560.0) {  // converged: the filter has run since t = 0
      sigma_sum += r.estimate.attitude_covariance_rad2.diagonal().cwiseSqrt();
      ++sigma_n;
    }
    bias_error = r.estimate.gyro_bias_B - r.gyro_bias_true_B;
  });
  const MissionSummary wahba = runSummary(setup("wahba", one_orbit_after_slew));
  RecordProperty("mekf_error_mean_p95_deg", std::to_string(mekf.estimation_error_mean_deg) + " / " +
                                                std::to_string(mekf.estimation_error_p95_deg));
  RecordProperty("wahba_error_mean_p95_deg", std::to_string(wahba.estimation_error_mean_deg) +
                                                 " / " +
                                                 std::to_string(wahba.estimation_error_p95_deg));
  EXPECT_LT(mekf.estimation_error_mean_deg, 0.006);
  EXPECT_LT(mekf.estimation_error_p95_deg, 0.015);
  EXPECT_LT(3.0 * mekf.estimation_error_mean_deg, wahba.estimation_error_mean_deg);
  EXPECT_LT(3.0 * mekf.estimation_error_p95_deg, wahba.estimation_error_p95_deg);

  // Farrenkopf: each axis with the three-star information of its direction; the boresight
  // is body -y (docs/model.md "Frames").
  const StarAxisNoise n = expectedStarAxisNoise(m.onboard.star_tracker.sigma_rad,
                                                m.onboard.star_tracker.fov_half_angle_rad);
  const double dt = m.onboard.control_period_s;
  const double cross = farrenkopfSteadyState(n.cross_boresight_rad, m.onboard.gyro.arw_rad_sqrt_s,
                                             m.onboard.gyro.rrw_rad_s_sqrt_s, dt)
                           .attitude_post_rad;
  const double about = farrenkopfSteadyState(n.about_boresight_rad, m.onboard.gyro.arw_rad_sqrt_s,
                                             m.onboard.gyro.rrw_rad_s_sqrt_s, dt)
                           .attitude_post_rad;
  const Vec3 predicted(cross, about, cross);
  const Vec3 filter = sigma_sum / static_cast<double>(sigma_n);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(filter(i), predicted(i), 0.3 * predicted(i)) << "axis " << i;
  }
  RecordProperty("farrenkopf_sigma_arcsec", std::to_string(cross * kRadToDeg * 3600) + " across, " +
                                                std::to_string(about * kRadToDeg * 3600) +
                                                " about");
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(bias_error(i)), 0.5 * kDegH) << "axis " << i;
}

TEST(MekfMission, BiasStepAbsorbedAndPointingRecovers) {
  // Sun pointing from 2670 s; the step at 3000 s (0.05 deg/s about x, to the end).
  const double duration = 4500.0;  // before the eclipse at 4617 s
  const MissionSummary clean = runSummary(setup("mekf", duration));
  double error_60s = NAN;
  const MissionSummary fault = runSummary(
      setup("mekf", duration, 1, {"gyro_bias_step start=3000 bias_deg_s=0.05,0,0"}),
      [&](const TickRecord& r) {
        if (std::abs(r.t_s - 3060.0) < 1e-6) {
          error_60s = (r.estimate.gyro_bias_B - r.gyro_bias_true_B).cwiseAbs().maxCoeff();
        }
      });
  EXPECT_LT(error_60s, 0.01 * 0.05 * kDegToRad) << error_60s / kDegH << " deg/h";
  const std::size_t sun = static_cast<std::size_t>(Mode::SUN_POINTING);
  // Steady state: more than 400 s after the last mode change (the bias step is no mode
  // change, so these ticks include the 400+ s after it).
  EXPECT_LT(fault.steady_error_p95_deg[sun], 1.1 * clean.steady_error_p95_deg[sun]);
  RecordProperty("bias_error_60s_deg_h", std::to_string(error_60s / kDegH));
}

TEST(MekfMission, BlackoutStaysInsideThreeSigma) {
  int checked = 0, outside = 0;
  runSummary(setup("mekf", 3600.0, 1, {"star_tracker_blackout start=3000 duration=300"}),
             [&](const TickRecord& r) {
               if (r.t_s < 3000.0 || r.t_s >= 3300.0) return;
               const Vec3 e = attitudeError(r.truth.A_BN, r.estimate.A_BN);
               const Vec3 s = r.estimate.attitude_covariance_rad2.diagonal().cwiseSqrt();
               for (int i = 0; i < 3; ++i) outside += std::abs(e(i)) > 3.0 * s(i);
               ++checked;
             });
  EXPECT_EQ(checked, 3000);
  EXPECT_EQ(outside, 0);
}

TEST(MekfMission, NeesOverFiftySeedsIsConsistent) {
  const int runs = 50;
  const double t0 = 300.0, t1 = 900.0;  // after convergence, during detumbling (fast rates)
  const int steps = static_cast<int>((t1 - t0) / 10.0);
  std::vector<double> nees(static_cast<std::size_t>(steps), 0.0);
  for (int seed = 1; seed <= runs; ++seed) {
    runSummary(setup("mekf", t1, static_cast<std::uint64_t>(seed)), [&](const TickRecord& r) {
      const long k = std::lround((r.t_s - t0) / 10.0);
      if (r.t_s < t0 || std::abs(r.t_s - t0 - 10.0 * k) > 1e-6 || k >= steps) return;
      const Vec3 e = attitudeError(r.truth.A_BN, r.estimate.A_BN);
      nees[static_cast<std::size_t>(k)] +=
          e.dot(r.estimate.attitude_covariance_rad2.ldlt().solve(e)) / runs;
    });
  }
  const double lo = chiSquareQuantile(0.025, 3 * runs) / runs;
  const double hi = chiSquareQuantile(0.975, 3 * runs) / runs;
  int inside = 0;
  double mean = 0.0;
  for (double v : nees) {
    inside += v >= lo && v <= hi;
    mean += v / steps;
  }
  RecordProperty("anees", std::to_string(mean) + " (band " + std::to_string(lo) + " - " +
                              std::to_string(hi) + "), inside " + std::to_string(inside) + " of " +
                              std::to_string(steps));
  EXPECT_GT(mean, lo);
  EXPECT_LT(mean, hi);
  // 95 % band: allow a few more outside than 5 % (the steps are correlated in time).
  EXPECT_GE(inside, static_cast<int>(0.85 * steps));
}

}  // namespace
