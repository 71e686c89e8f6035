// Momentum management through the whole headless mission (issue 11; docs/model.md
// "Actuators"): every desaturation (at a pericenter, on high momentum, commanded, with a
// failed wheel) removes the stored wheel momentum |A h| with the jets while the wheels hold
// the attitude, and over ten days the momentum stays bounded.
//
// Bounds, and where they come from:
//  - removal: at least 90 % of |A h| at the window's start, or less than the pulse quantum
//    min_j |T_thr_j| dt = 8.25e-5 N m s (one jet for one tick: the smallest impulse the
//    allocator can command, since commands are held per tick; issue 11);
//  - during the window: true pointing error below 0.5 deg and rate error (body rate minus
//    the target frame's rate) below 0.05 deg/s (issue 11);
//  - ten days: peak wheel momentum after the first day below 50 % of h_max = 0.010 N m s,
//    and no secular growth of |H_N| (issue 11).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/fsw/guidance.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/mission/statistics.h"

using namespace adcs;

namespace {

struct Window {
  double start_s = 0.0, end_s = 0.0;
  std::string entry_reason;
  double stored_start_Nms = 0.0, stored_end_Nms = 0.0;
  double max_error_deg = 0.0, max_rate_error_deg_s = 0.0;
  int pulse_ticks = 0;
};

double quantum_Nms(const PlantConfig& p) {
  double q = INFINITY;
  for (int j = 0; j < 4; ++j) q = std::min(q, p.jets.torque_B.col(j).norm());
  return q * p.control_period_s;
}

struct MissionRun {
  std::vector<Window> windows;
  PlantConfig plant;
};

/// Runs `duration_s` and collects every DESATURATION window. `before_tick` may command.
MissionRun runMission(
    MapParamSource cfg, double duration_s,
    const std::function<void(MissionSimulation&, const TickRecord&)>& after_tick = {}) {
  MissionRun out;
  out.plant = loadPlantConfig(cfg);
  out.plant.mission.duration_s = duration_s;
  const OnboardConfig onboard = loadOnboardConfig(cfg);
  MissionSimulation sim(out.plant, onboard, ActuatorConfig::kWheelsAndJets);
  OnboardGuidance guidance(onboard.orbit, onboard.sun,
                           MissionClock::fromIso8601(onboard.epoch_utc));
  const Mat34& A = out.plant.wheels.A_rw;
  std::optional<Window> open;
  for (long k = 0; k < sim.ticks(); ++k) {
    const TickRecord r = sim.tick();
    const double stored = (A * r.truth.h_rw_Nms).norm();
    const bool desat = r.command.mode == Mode::DESATURATION;
    if (desat && !open) {
      open = Window{};
      open->start_s = r.t_s;
      open->stored_start_Nms = stored;
      open->entry_reason = r.command.transition ? r.command.transition->reason : "";
    }
    if (open) {
      if (!desat) {
        open->end_s = r.t_s;
        open->stored_end_Nms = stored;
        out.windows.push_back(*open);
        open.reset();
      } else {
        const GuidanceSample g = guidance.at(r.t_s);
        const Vec3 w_T = r.command.target == PointingTarget::SUN ? g.omega_SN_S : g.omega_LN_L;
        const Vec3 w_T_B = r.truth.A_BN * r.command.A_TN.transpose() * w_T;
        open->max_rate_error_deg_s =
            std::max(open->max_rate_error_deg_s, (r.truth.omega_BN_B - w_T_B).norm() * kRadToDeg);
        open->max_error_deg = std::max(open->max_error_deg, r.true_error_angle_rad * kRadToDeg);
        open->pulse_ticks += std::any_of(r.applied.jet_on.begin(), r.applied.jet_on.end(),
                                         [](bool on) { return on; });
      }
    }
    if (after_tick) after_tick(sim, r);
  }
  return out;
}

void expectRemoved(const MissionRun& r, const std::string& what) {
  ASSERT_FALSE(r.windows.empty()) << what << ": no desaturation";
  const double q = quantum_Nms(r.plant);
  for (const Window& w : r.windows) {
    const std::string at = what + " window at " + std::to_string(w.start_s) + " s (" +
                           w.entry_reason.substr(0, 40) + ")";
    EXPECT_TRUE(w.stored_end_Nms <= 0.1 * w.stored_start_Nms || w.stored_end_Nms < q)
        << at << ": |A h| " << w.stored_start_Nms << " -> " << w.stored_end_Nms << " N m s";
    EXPECT_LT(w.max_error_deg, 0.5) << at;
    EXPECT_LT(w.max_rate_error_deg_s, 0.05) << at;
    testing::Test::RecordProperty(what + "_" + std::to_string(static_cast<int>(w.start_s)),
                                  std::to_string(w.stored_start_Nms) + " -> " +
                                      std::to_string(w.stored_end_Nms) + " N m s in " +
                                      std::to_string(w.end_s - w.start_s) + " s, error " +
                                      std::to_string(w.max_error_deg) + " deg, rate error " +
                                      std::to_string(w.max_rate_error_deg_s) + " deg/s, " +
                                      std::to_string(w.pulse_ticks) + " pulse ticks");
  }
}

MapParamSource withWheelMomenta(const std::vector<double>& h, const std::string& sun_model) {
  MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  cfg.set("mission/initial_wheel_momentum_nms", h);
  cfg.set("environment/sun_model", sun_model);
  return cfg;
}

// The first pericenter desaturation (t = 5677 s) of missions whose wheels start loaded.
TEST(Momentum, PericenterDesaturationRemovesLoadedMomentum) {
  for (const std::string sun : {"ephemeris", "report"}) {
    const MissionRun r =
        runMission(withWheelMomenta({0.004, -0.003, 0.002, -0.001}, sun), 5677.0 + 700.0);
    expectRemoved(r, "pericenter, " + sun + " Sun");
    EXPECT_GT(r.windows.front().stored_start_Nms, 1e-3) << "the load must survive to the window";
  }
}

// Above 80 % of h_max at the start of pointing (|h_1| = 0.019 > 0.016 N m s, mostly in the
// wheels' null space, which the slew does not touch): a momentum-triggered desaturation that
// must bring both the body-frame and the null-space momentum down.
TEST(Momentum, HighMomentumTriggersTheSameDesaturation) {
  const MissionRun r = runMission(
      withWheelMomenta({0.017 + 0.002, -0.017, 0.017, -0.017}, "ephemeris"), 2560.0 + 1500.0);
  expectRemoved(r, "momentum-triggered");
  ASSERT_FALSE(r.windows.empty());
  EXPECT_NE(r.windows.front().entry_reason.find("wheel momentum above"), std::string::npos)
      << r.windows.front().entry_reason;
}

// Commanded through the mode manager (fsw/set_mode in the graph) during Sun pointing.
TEST(Momentum, CommandedDesaturationRemovesMomentum) {
  bool commanded = false;
  const MissionRun r =
      runMission(withWheelMomenta({0.003, 0.003, -0.003, 0.0}, "ephemeris"), 4000.0,
                 [&](MissionSimulation& sim, const TickRecord& t) {
                   if (!commanded && t.t_s >= 3000.0 && t.command.mode == Mode::SUN_POINTING) {
                     ASSERT_TRUE(sim.modeStage().command(Mode::DESATURATION).accepted);
                     commanded = true;
                   }
                 });
  ASSERT_TRUE(commanded);
  expectRemoved(r, "commanded");
}

// rw_3 fails at 2600 s (detected by its tachometer, then eq. (14) and the desaturation use
// the other three): the pericenter desaturation still removes the body's stored momentum.
TEST(Momentum, ThreeWheelsDesaturate) {
  MapParamSource cfg = withWheelMomenta({0.003, -0.002, 0.0, -0.001}, "ephemeris");
  cfg.set("mission/faults", std::vector<std::string>{"wheel_failed unit=3 start=2600"});
  const MissionRun r = runMission(cfg, 5677.0 + 700.0);
  expectRemoved(r, "three wheels");
}

// Ten days of the default mission with wheels and jets, headless (the 90-day version is a
// benchmark: README "Tools"). A desaturation at every pericentre keeps the wheels far from
// their limit and the total momentum from growing: the peak wheel momentum after the first
// day below 50 % of h_max, and the daily mean |H_N| of the last day within 1.5x that of the
// second (the first holds the detumbling).
TEST(Momentum, TenDaysStayBounded) {
  MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  PlantConfig plant = loadPlantConfig(cfg);
  plant.mission.duration_s = 10.0 * kSecondsPerDay;
  MissionSimulation sim(plant, loadOnboardConfig(cfg), ActuatorConfig::kWheelsAndJets);
  MissionStatistics stats(sim.orbitPeriod_s(), sim.controlPeriod_s());
  for (long k = 0; k < sim.ticks(); ++k) stats.add(sim.tick());
  const MissionSummary s = stats.summary();
  ASSERT_EQ(s.days.size(), 10u);
  EXPECT_LT(s.peak_wheel_momentum_after_first_day_Nms, 0.5 * plant.wheels.max_momentum_Nms);
  EXPECT_LT(s.days.back().H_N_mean_Nms, 1.5 * s.days[1].H_N_mean_Nms);
  // One desaturation per orbit at least: 10 days are 152.2 orbits.
  EXPECT_GE(s.desaturations, 152);
  RecordProperty("peak_after_day_1_nms", std::to_string(s.peak_wheel_momentum_after_first_day_Nms));
  RecordProperty("H_N_mean_day2_day10_nms", std::to_string(s.days[1].H_N_mean_Nms) + " / " +
                                                std::to_string(s.days.back().H_N_mean_Nms));
  RecordProperty("propellant_g", std::to_string(s.propellant_total_kg * 1e3));
}

}  // namespace
