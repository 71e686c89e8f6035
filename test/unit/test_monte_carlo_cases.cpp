// The dispersed runs whose failures docs/results.md "The flight software in its own Monte
// Carlo" traces to their causes, run again from their stored inputs
// (test/data/campaign_runs/run_NNN.yaml: the overrides the campaign wrote), and the jet
// selection at the state where run 2 stalled. The bounds are the campaign's requirements
// (config/campaigns/default.yaml): below 0.1 deg/s at the first SLEW tick, below 6.4 g of
// detumbling propellant (twice the report scenario's 3.2 g), no SAFE without a fault.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/mission/simulation.h"

namespace adcs {
namespace {

struct Outcome {
  double rate_at_first_slew_deg_s = NAN;
  double detumbling_propellant_g = NAN;
  bool safe = false;
  double t_end_s = 0.0;
};

/// The run of `file` up to its first SLEW tick plus `after_s`.
Outcome run(const std::string& file, double after_s) {
  MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  loadYamlFile(std::string(ADCS_SOURCE_DIR) + "/test/data/campaign_runs/" + file, cfg);
  PlantConfig plant = loadPlantConfig(cfg);
  plant.mission.duration_s = 8237.0;  // the campaign's length
  MissionSimulation sim(plant, loadOnboardConfig(cfg), ActuatorConfig::kWheelsAndJets);
  Outcome o;
  double t_stop = INFINITY;
  for (long k = 0; k < sim.ticks() && sim.time_s() < t_stop; ++k) {
    const TickRecord r = sim.tick();
    o.safe = o.safe || r.command.mode == Mode::SAFE;
    if (r.command.mode == Mode::SLEW && std::isnan(o.rate_at_first_slew_deg_s)) {
      o.rate_at_first_slew_deg_s = r.truth.omega_BN_B.norm() * kRadToDeg;
      o.detumbling_propellant_g = r.truth.propellant_used_kg * 1e3;
      t_stop = r.t_s + after_s;
    }
    o.t_end_s = r.t_s;
  }
  return o;
}

// Run 2: the coarse phase parked near 9.5 deg/s from 30 s to 2500 s, firing jets {1, 2}
// (17.8 g), and handed 6.1 deg/s to the slew.
TEST(MonteCarloCases, Run2DetumblesInsteadOfStalling) {
  const Outcome o = run("run_002.yaml", 10.0);
  EXPECT_LT(o.rate_at_first_slew_deg_s, 0.1);  // measured 0.016
  EXPECT_LT(o.detumbling_propellant_g, 6.4);   // measured 1.73
  EXPECT_FALSE(o.safe);
}

// Run 75: the coarse cut-off reached at 100 s with 1.00 of 1.05 deg/s in roll, which the 60 s
// fine phase could not remove (0.40 deg/s at the first SLEW tick).
TEST(MonteCarloCases, Run75FinishesItsFinePhaseBeforeTheSlew) {
  const Outcome o = run("run_075.yaml", 10.0);
  EXPECT_LT(o.rate_at_first_slew_deg_s, 0.1);  // measured 0.014 after a 105 s fine phase
  EXPECT_FALSE(o.safe);
}

// Run 361: the fine phase's exit read the observer's rate, which lagged the gyro by up to
// 0.14 deg/s while the jets fired a pair on most ticks: it ended on an estimate of 0.038
// deg/s with the body at 0.142 deg/s. On the measured rate it hands over 0.045 deg/s.
TEST(MonteCarloCases, Run361LeavesTheFinePhaseOnTheMeasuredRate) {
  const Outcome o = run("run_361.yaml", 10.0);
  EXPECT_LT(o.rate_at_first_slew_deg_s, 0.1);  // measured 0.045
  EXPECT_FALSE(o.safe);
}

// Run 150: a stuck-open jet declared 25 s after separation (the observer's lag read as a
// fault), then 100 g burnt in SAFE. Through the first orbit of pointing: no SAFE.
TEST(MonteCarloCases, Run150RaisesNoFalseAlarm) {
  const Outcome o = run("run_150.yaml", 5677.0);
  EXPECT_FALSE(o.safe) << "SAFE before " << o.t_end_s << " s";
  EXPECT_LT(o.rate_at_first_slew_deg_s, 0.1);
}

// A state of run 2's stall (its CSV at t = 2067.6 s: w = [-5.784, -1.259, -8.058] deg/s; 71 %
// of the stall's firing ticks were like it), with the flight software's nominal jets and
// inertia. The coarse law's request is 0.069 N m, a
// hundred times the jets' torque; the nearest combination in the residual's sense is jets
// {1, 2} (mask 3), whose torque adds to the body's momentum J w. The damping selection never
// does, at that state or any other.
TEST(MonteCarloCases, TheDampingSelectionNeverAddsMomentum) {
  MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  const OnboardConfig c = loadOnboardConfig(cfg);
  const JetSelector jets(c.jets);
  const Mat3& J = c.spacecraft.inertia_B;
  const Vec3 w = Vec3(-5.784, -1.259, -8.058) * kDegToRad;
  const Vec3 T_c = detumbleCoarseTorque(c.control.detumble, w);
  const JetSelection nearest = jets.select(T_c);
  EXPECT_EQ(nearest.mask, 3U);
  EXPECT_GT(nearest.torque_B.dot(J * w), 0.0);
  const JetSelection damping = jets.selectDamping(T_c, J * w);
  EXPECT_LT(damping.torque_B.dot(J * w), 0.0);
  // Any rate and request: never a combination adding to |J w| (a deterministic sweep).
  for (int i = 0; i < 2000; ++i) {
    const Vec3 wi(std::sin(1.3 * i), std::cos(0.7 * i + 1.0), std::sin(0.31 * i + 2.0));
    const Vec3 Ti = detumbleCoarseTorque(c.control.detumble, 0.2 * wi);
    ASSERT_LE(jets.selectDamping(Ti, J * (0.2 * wi)).torque_B.dot(J * wi), 0.0) << i;
  }
}

}  // namespace
}  // namespace adcs
