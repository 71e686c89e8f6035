// The headless mission with the report's defaults and a fixed seed: detumbling, the mode
// sequence, pointing with each actuator configuration, propellant, determinism. Expected
// numbers: the report (section 9) and docs/model.md "Results the report gives";
// where the project measures otherwise, docs/results.md explains why.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/mission/statistics.h"

using namespace adcs;

namespace {

struct MissionRun {
  MissionSummary summary;
  std::vector<Transition> transitions;
  std::vector<double> rate_deg_s;  // true |w| per tick
  std::vector<double> h_max_before_desat, h_max_after_desat;
  TruthState final_state;
};

MissionRun runMission(ActuatorConfig actuators, double orbits_of_pointing, std::uint64_t seed = 1) {
  const MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  PlantConfig plant = loadPlantConfig(cfg);
  plant.mission.seed = seed;
  const OnboardConfig flight = loadOnboardConfig(cfg);
  MissionSimulation sim(plant, flight, actuators);
  const double duration = flight.modes.detumble_coarse_duration_s +
                          flight.modes.detumble_fine_duration_s +
                          orbits_of_pointing * sim.orbitPeriod_s();
  const long ticks = std::lround(duration / sim.controlPeriod_s());
  MissionStatistics stats(sim.orbitPeriod_s(), sim.controlPeriod_s());
  MissionRun run;
  double h_at_desat_start = -1.0;
  for (long k = 0; k < ticks; ++k) {
    const TickRecord r = sim.tick();
    stats.add(r);
    run.rate_deg_s.push_back(r.truth.omega_BN_B.norm() * kRadToDeg);
    if (r.command.transition) {
      run.transitions.push_back(*r.command.transition);
      const double h = r.truth.h_rw_Nms.cwiseAbs().maxCoeff();
      if (r.command.transition->to == Mode::DESATURATION) h_at_desat_start = h;
      if (r.command.transition->from == Mode::DESATURATION) {
        run.h_max_before_desat.push_back(h_at_desat_start);
        run.h_max_after_desat.push_back(h);
      }
    }
  }
  run.summary = stats.summary();
  run.final_state = sim.truth().sample().state;
  return run;
}

std::vector<Mode> sequence(const MissionRun& run) {
  std::vector<Mode> s{Mode::DETUMBLE_COARSE};
  for (const auto& t : run.transitions) s.push_back(t.to);
  return s;
}

}  // namespace

class WheelsMission : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new MissionRun(runMission(ActuatorConfig::kWheelsAndJets, 1.2));
  }
  static void TearDownTestSuite() { delete run_; }
  static MissionRun* run_;
};
MissionRun* WheelsMission::run_ = nullptr;

TEST_F(WheelsMission, DetumblesAsTheReportDoes) {
  const MissionRun& r = *run_;
  // Phase 1 ends at 2500 s with |w| just under its jet cut-off 0.02 rad/s = 1.146 deg/s
  // (one 0.1 s pulse changes w by up to 0.05 deg/s): the report's "< 1 deg/s within
  // 2500 s" needs the fine phase here, which gets there within its first seconds.
  EXPECT_LT(r.rate_deg_s[24999], 0.02 * kRadToDeg);
  EXPECT_GT(r.rate_deg_s[24999], 0.9);
  EXPECT_GT(r.summary.detumble_time_to_1deg_s, 0.0);
  EXPECT_LT(r.summary.detumble_time_to_1deg_s, 2510.0);
  // Fine phase (60 s, observer): report ~0.03 deg/s; the bound 0.05 deg/s.
  EXPECT_LT(r.summary.rate_after_fine_deg_s, 0.05);
  EXPECT_GT(r.summary.rate_after_fine_deg_s, 0.005);
}

TEST_F(WheelsMission, ModesInTheExpectedOrder) {
  const std::vector<Mode> s = sequence(*run_);
  ASSERT_GE(s.size(), 7u);
  EXPECT_EQ(s[0], Mode::DETUMBLE_COARSE);
  EXPECT_EQ(s[1], Mode::DETUMBLE_FINE);
  EXPECT_EQ(s[2], Mode::SLEW);
  // The default ephemeris Sun: sunlit after the slew, then eclipse, pericenter in eclipse.
  EXPECT_EQ(s[3], Mode::SUN_POINTING);
  EXPECT_EQ(s[4], Mode::EARTH_POINTING);
  EXPECT_EQ(s[5], Mode::DESATURATION);
  EXPECT_EQ(s[6], Mode::EARTH_POINTING);
  for (const auto& t : run_->transitions) EXPECT_FALSE(t.reason.empty());
  EXPECT_EQ(std::count(s.begin(), s.end(), Mode::SAFE), 0);
}

TEST_F(WheelsMission, PointsWithBoundedErrorAndDesaturatesAtPericenter) {
  const MissionSummary& m = run_->summary;
  // Sun pointing with wheels: measured p95 ~0.12 deg (docs/results.md); bound with margin.
  const auto sun = static_cast<std::size_t>(Mode::SUN_POINTING);
  EXPECT_LT(m.error_p95_deg[sun], 0.5);
  // Each SUN <-> EARTH switch re-points the body by ~110 deg with the wheels' 1 mN m bound:
  // the maximum is that switch, the mean stays small.
  EXPECT_LT(m.pointing_error_mean_deg, 2.0);
  EXPECT_LT(m.peak_wheel_momentum_Nms, 0.020);  // report: well below the 0.020 N m s limit
  ASSERT_GE(run_->h_max_before_desat.size(), 1u);
  for (std::size_t i = 0; i < run_->h_max_before_desat.size(); ++i) {
    EXPECT_LT(run_->h_max_after_desat[i], run_->h_max_before_desat[i]);  // momentum dumped
  }
  EXPECT_GT(m.star_tracker_availability, 0.99);
}

// The statistics count a transition at each change of the commanded mode (the graph's
// monitor has no Transition to give them): the same count as the mode stage's transitions.
TEST_F(WheelsMission, StatisticsCountTheStagesTransitions) {
  const MissionRun& r = *run_;
  long desaturations = 0;
  for (const Transition& t : r.transitions) desaturations += t.to == Mode::DESATURATION;
  EXPECT_EQ(r.summary.transitions, static_cast<long>(r.transitions.size()));
  EXPECT_EQ(r.summary.desaturations, desaturations);
}

TEST(Statistics, TransitionsAreChangesOfTheCommandedMode) {
  MissionStatistics stats(5677.0, 0.1);
  const Mode modes[] = {Mode::DETUMBLE_FINE, Mode::DETUMBLE_FINE, Mode::SLEW,
                        Mode::SUN_POINTING,  Mode::DESATURATION,  Mode::DESATURATION};
  for (int k = 0; k < 6; ++k) {
    TickRecord rec;  // no command.transition, as the monitor builds it
    rec.t_s = 0.1 * k;
    rec.command.mode = modes[k];
    rec.truth.omega_BN_B = Vec3(0.001 * k, 0.0, 0.0);  // |w| = k mrad/s
    stats.add(rec);
  }
  const MissionSummary s = stats.summary();
  EXPECT_EQ(s.transitions, 3);
  EXPECT_EQ(s.desaturations, 1);
  EXPECT_NEAR(s.rate_after_fine_deg_s, 0.002 * kRadToDeg, 1e-12);  // at the first SLEW tick
}

TEST(Statistics, PointingModesHaveAnErrorAngleAndThePointingStatisticsStartAfterTheSlew) {
  // isPointingMode: the modes with an attitude target (mode_machine.h).
  for (Mode m : allModes()) {
    const bool pointed = m == Mode::SLEW || m == Mode::SUN_POINTING || m == Mode::EARTH_POINTING ||
                         m == Mode::DESATURATION;
    EXPECT_EQ(isPointingMode(m), pointed) << modeName(m);
  }
  // Error angles 10 deg in SLEW, 1 deg in SUN_POINTING: "pointing (all)" is SUN's alone.
  MissionStatistics stats(5677.0, 0.1);
  const Mode modes[] = {Mode::SLEW, Mode::SLEW, Mode::SUN_POINTING, Mode::SUN_POINTING};
  for (int k = 0; k < 4; ++k) {
    TickRecord rec;
    rec.t_s = 0.1 * k;
    rec.command.mode = modes[k];
    rec.true_error_angle_rad = (k < 2 ? 10.0 : 1.0) / kRadToDeg;
    stats.add(rec);
  }
  const MissionSummary s = stats.summary();
  EXPECT_NEAR(s.error_mean_deg[static_cast<std::size_t>(Mode::SLEW)], 10.0, 1e-12);
  EXPECT_NEAR(s.pointing_error_mean_deg, 1.0, 1e-12);
  EXPECT_NEAR(s.pointing_error_max_deg, 1.0, 1e-12);
}

TEST(Statistics, MissionStatisticsOfAPlantTakeItsFaultStartAndWheelLimit) {
  // config/: the wheel limit is actuators/wheels/max_momentum_nms = 0.020 N m s.
  PlantConfig plant = loadPlantConfig(loadConfigDirectory(ADCS_CONFIG_DIR));
  EXPECT_LT(missionStatistics(plant).summary().fault_start_s, 0.0);  // no fault configured
  plant.mission.faults.add(parseFault("wheel_failed unit=2 start=4000"));
  plant.mission.faults.add(parseFault("jet_stuck_on unit=1 start=3000 duration=10"));
  const MissionSummary s = missionStatistics(plant).summary();
  EXPECT_EQ(s.fault_start_s, 3000.0);  // the earliest
  EXPECT_EQ(s.wheel_max_momentum_Nms, 0.020);
  EXPECT_EQ(s.orbit_period_s, plant.orbitPeriod_s());
  const std::string text = formatSummary(s, "t");
  EXPECT_NE(text.find("(limit 0.020)"), std::string::npos) << text;
  EXPECT_NE(text.find(std::string("(report: ") + kReportReference.detumble_time + ")"),
            std::string::npos)
      << text;
  plant.wheels.max_momentum_Nms = 0.05;  // the configured value, not a constant
  EXPECT_NE(formatSummary(missionStatistics(plant).summary(), "t").find("(limit 0.050)"),
            std::string::npos);
}

TEST(Mission, JetsOnlyPointsAndBurnsFarMoreThanWheels) {
  const MissionRun jets = runMission(ActuatorConfig::kJets, 1.2);
  const MissionRun wheels = runMission(ActuatorConfig::kWheelsAndJets, 1.2);
  // Jets only: pointing error bounded (measured mean ~5 deg, dominated by the 110 deg
  // SUN <-> EARTH re-pointing); propellant per orbit: report 12.9 g, measured ~9 g.
  EXPECT_LT(jets.summary.pointing_error_mean_deg, 10.0);
  EXPECT_GT(jets.summary.propellant_per_orbit_kg * 1e3, 5.0);
  EXPECT_LT(jets.summary.propellant_per_orbit_kg * 1e3, 15.0);
  // Wheels use far less propellant than jets only (report: 0.035 g vs 12.9 g per orbit).
  EXPECT_LT(wheels.summary.propellant_per_orbit_kg, 0.01 * jets.summary.propellant_per_orbit_kg);
  EXPECT_LT(wheels.summary.pointing_error_mean_deg, jets.summary.pointing_error_mean_deg);
  EXPECT_EQ(jets.summary.peak_wheel_momentum_Nms, 0.0);  // jets only never spin the wheels
}

TEST(Mission, SameSeedSameTrajectoryOtherSeedDifferent) {
  const MissionRun a = runMission(ActuatorConfig::kWheelsAndJets, 0.05, 7);
  const MissionRun b = runMission(ActuatorConfig::kWheelsAndJets, 0.05, 7);
  const MissionRun c = runMission(ActuatorConfig::kWheelsAndJets, 0.05, 8);
  EXPECT_EQ(a.final_state.A_BN, b.final_state.A_BN);
  EXPECT_EQ(a.final_state.omega_BN_B, b.final_state.omega_BN_B);
  EXPECT_EQ(a.final_state.propellant_used_kg, b.final_state.propellant_used_kg);
  EXPECT_NE(a.final_state.omega_BN_B, c.final_state.omega_BN_B);
}
