// The plant's stages as the truth_dynamics node and adcs_sim run them, and the seams between
// the truth and the flight software (issue 10): what the hardware reports having done, the
// tick grid of injected faults, and the stages chained in tick order against adcs_sim.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/fsw/stages.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/plant/stages.h"

using namespace adcs;

namespace {

MapParamSource shipped() { return loadConfigDirectory(ADCS_CONFIG_DIR); }

// sim/applied_command is what the hardware did over the tick: the jets that were open (after
// faults), the wheel rates after the wheels' limits, and the delivered torque
// T_p = T_jets - A h_dot - w x A h that ActuatorCommand.msg defines, with the true w and h at
// the start of the tick (docs/model.md "Attitude determination").
TEST(TruthStage, AppliedCommandIsWhatTheHardwareDid) {
  MapParamSource cfg = shipped();
  // Wheels near the limit, a spinning body: the limits and the gyroscopic term both matter.
  cfg.set("mission/initial_wheel_momentum_nms", std::vector<double>{0.0199, -0.0199, 0.01, 0.0});
  cfg.set("mission/initial_rate_deg_s", std::vector<double>{2.0, -1.0, 3.0});
  cfg.set("mission/faults", std::vector<std::string>{"jet_stuck_off unit=1 start=0"});
  const PlantConfig plant = loadPlantConfig(cfg);
  TruthStage truth(plant);
  const TruthSample before = truth.sample();
  ActuatorCommand u;
  u.jet_on = {true, true, false, false};
  u.h_dot_rw_Nm = Vec4(3e-3, -3e-3, 1e-2, 0.0);  // beyond the limits of wheels 1-3
  const ActuatorCommand applied = truth.step(u);

  const WheelSet& w = plant.wheels;
  const Vec4 limited = limitWheelRates(u.h_dot_rw_Nm, before.state.h_rw_Nms, w, 0.1);
  EXPECT_EQ(applied.h_dot_rw_Nm, limited);
  EXPECT_LT(applied.h_dot_rw_Nm(0), u.h_dot_rw_Nm(0));  // wheel 1 stopped at its limit
  EXPECT_FALSE(applied.jet_on[0]);                      // stuck closed
  EXPECT_TRUE(applied.jet_on[1]);
  const Vec3 T_jets = plant.jets.torque_B.col(1);
  EXPECT_EQ(applied.T_jets_B, T_jets);
  const Vec3 Ah = w.A_rw * before.state.h_rw_Nms;
  const Vec3 expected = T_jets - w.A_rw * limited - before.state.omega_BN_B.cross(Ah);
  EXPECT_LT((applied.T_p_B - expected).norm(), 1e-18);
  EXPECT_GT(before.state.omega_BN_B.cross(Ah).norm(), 1e-6);  // the term is not negligible
  EXPECT_DOUBLE_EQ(applied.propellant_rate_kg_s, plant.jets.massFlowPerJet_kg_s());
  // The momentum the wheels actually took, h(t + dt) - h(t) = h_dot dt (the tachometer).
  const Vec4 dh = truth.sample().state.h_rw_Nms - before.state.h_rw_Nms;
  EXPECT_LT((dh - 0.1 * limited).norm(), 1e-15);
}

// A fault requested before the first tick lands on the configured tick grid, whatever the
// control period (it used to be snapped to 0.1 s until the first tick had run).
TEST(TruthStage, FaultStartsSnapToTheConfiguredTickGrid) {
  MapParamSource cfg = shipped();
  cfg.set("mission/control_period_s", 0.25);
  cfg.set("sensors/gyro/sample_rate_hz", 4.0);
  cfg.set("sensors/star_tracker/rate_hz", 4.0);
  TruthStage truth(loadPlantConfig(cfg));
  Fault f;
  f.kind = FaultKind::STAR_TRACKER_BLACKOUT;
  f.start_s = 0.3;  // between ticks 1 (0.25 s) and 2 (0.5 s)
  EXPECT_DOUBLE_EQ(truth.schedule(f).start_s, 0.5);
  f.start_s = 0.0;  // the current tick may already be measured: the next one
  EXPECT_DOUBLE_EQ(truth.schedule(f).start_s, 0.25);
  for (int k = 0; k < 3; ++k) truth.step(ActuatorCommand{});
  f.start_s = 0.1;  // in the past: the next tick
  EXPECT_DOUBLE_EQ(truth.schedule(f).start_s, 1.0);
}

// A control rate faster than the star tracker (100 Hz control, 10 Hz tracker): a sample on
// every 10th tick, nothing between, and the sample sequence of the 10 Hz default (the same
// draws on the same truth), so the tracker's noise does not depend on the control rate.
TEST(StarTrackerStage, SamplesOnWholeTicksOfAFasterControlRate) {
  MapParamSource fast = shipped();
  fast.set("mission/control_period_s", 0.01);
  fast.set("sensors/gyro/sample_rate_hz", 100.0);
  StarTrackerStage at100(loadPlantConfig(fast));
  StarTrackerStage at10(loadPlantConfig(shipped()));
  TruthSample truth = TruthStage(loadPlantConfig(shipped())).sample();
  // The Sun along BODY +y, opposite the boresight (BODY -y): the tracker is not blinded.
  truth.environment.sun_dir_N = truth.state.A_BN.transpose() * Vec3(0, 1, 0);
  for (long k = 0; k < 30; ++k) {
    truth.tick = k;
    const StarTrackerMeasurement m = at100.measure(truth);
    if (k % 10 != 0) {
      EXPECT_FALSE(m.valid) << "tick " << k;
      continue;
    }
    truth.tick = k / 10;
    const StarTrackerMeasurement ref = at10.measure(truth);
    ASSERT_TRUE(m.valid && ref.valid) << "tick " << k;
    for (std::size_t i = 0; i < m.s_B.size(); ++i) {
      EXPECT_EQ(m.s_B[i], ref.s_B[i]);
      EXPECT_EQ(m.v_N[i], ref.v_N[i]);
    }
  }
  // A tracker rate that is not a whole fraction of the control rate is refused by name.
  MapParamSource bad = shipped();
  bad.set("sensors/star_tracker/rate_hz", 3.0);
  try {
    loadPlantConfig(bad);
    ADD_FAILURE() << "3 Hz at a 10 Hz control rate was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors/star_tracker/rate_hz"), std::string::npos)
        << e.what();
  }
}

// Sensor faults travel with the truth sample, so each sensor applies them on its tick.
TEST(TruthStage, SensorFaultsTravelWithTheSample) {
  MapParamSource cfg = shipped();
  cfg.set("mission/faults", std::vector<std::string>{"star_tracker_blackout start=0.2 duration=0.2",
                                                     "gyro_bias_step start=0.3 bias_deg_s=1,0,0"});
  TruthStage truth(loadPlantConfig(cfg));
  std::vector<bool> blackout;
  std::vector<double> bias_x;
  for (int k = 0; k < 6; ++k) {
    blackout.push_back(truth.sample().sensor_faults.star_tracker_blackout);
    bias_x.push_back(truth.sample().sensor_faults.gyro_bias_rad_s.x());
    truth.step(ActuatorCommand{});
  }
  EXPECT_EQ(blackout, (std::vector<bool>{false, false, true, true, false, false}));
  EXPECT_EQ(bias_x[2], 0.0);
  EXPECT_NEAR(bias_x[3], kDegToRad, 1e-15);
}

// The tachometers read the truth's wheel momenta of the tick as they are (ideal sensors, no
// noise model: WheelTachometerStage), on every tick, a stepped truth's included.
TEST(WheelTachometerStage, ReadsTheTicksWheelMomenta) {
  MapParamSource cfg = shipped();
  cfg.set("mission/initial_wheel_momentum_nms", std::vector<double>{0.001, -0.002, 0.003, -0.004});
  TruthStage truth(loadPlantConfig(cfg));
  const WheelTachometerStage tachometers;
  EXPECT_EQ(tachometers.measure(truth.sample()).h_rw_Nms, Vec4(0.001, -0.002, 0.003, -0.004));
  ActuatorCommand spin;
  spin.h_dot_rw_Nm = Vec4(1e-4, 0.0, 0.0, 0.0);
  truth.step(spin);
  EXPECT_EQ(tachometers.measure(truth.sample()).h_rw_Nms, truth.sample().state.h_rw_Nms);
  EXPECT_NE(truth.sample().state.h_rw_Nms(0), 0.001);  // the wheel did spin up
}

// The stages chained in tick order (what each node calls) give adcs_sim's trajectory: the
// same CSV rows, to the last printed digit, for 300 s of the default mission.
TEST(Stages, ChainedInTickOrderTheyAreAdcsSim) {
  const MapParamSource cfg = shipped();
  PlantConfig plant = loadPlantConfig(cfg);
  plant.mission.duration_s = 300.0;
  const OnboardConfig onboard = loadOnboardConfig(cfg);
  TruthStage truth(plant);
  GyroStage gyro(plant);
  StarTrackerStage star(plant);
  const WheelTachometerStage tachometers;
  EstimatorStage estimator(onboard);
  FaultStage faults(onboard);
  ModeStage modes(onboard, ActuatorConfig::kWheelsAndJets);
  AllocatorStage allocator(onboard);
  std::optional<ActuatorCommand> previous;
  std::vector<TruthState> states;
  for (long k = 0; k < truth.ticks(); ++k) {
    const TruthSample s = truth.sample();
    states.push_back(s.state);
    const WheelMeasurement w = tachometers.measure(s);
    const AttitudeEstimate e = estimator.update(k, gyro.measure(s), star.measure(s),
                                                previous ? previous->T_p_B : Vec3::Zero());
    const FaultStatus& f = faults.update(k, e, w, previous ? &*previous : nullptr);
    const TorqueCommand c = modes.update(k, e, w, f).command;
    const ActuatorCommand u = allocator.update(k, c, e, w, f).command;
    previous = u;
    truth.step(u);
  }
  const std::string out = testing::TempDir() + "/stages_sim.csv";
  const std::string cmd = std::string(ADCS_TOOLS_DIR) + "/adcs_sim --quiet --duration 300 --out " +
                          out + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream f(out);
  std::string line;
  std::getline(f, line);  // header
  std::size_t row = 0;
  char buf[64];
  while (std::getline(f, line)) {
    ASSERT_LT(row, states.size());
    std::istringstream cols(line);
    std::string t, mode, wx, wy, wz, a11;
    std::getline(cols, t, ',');
    std::getline(cols, mode, ',');
    std::getline(cols, wx, ',');
    std::getline(cols, wy, ',');
    std::getline(cols, wz, ',');
    std::getline(cols, a11, ',');
    std::snprintf(buf, sizeof(buf), "%.9e", states[row].omega_BN_B.x());
    EXPECT_EQ(wx, buf) << "row " << row;
    std::snprintf(buf, sizeof(buf), "%.9e", states[row].omega_BN_B.z());
    EXPECT_EQ(wz, buf) << "row " << row;
    std::snprintf(buf, sizeof(buf), "%.12f", states[row].A_BN(0, 0));
    EXPECT_EQ(a11, buf) << "row " << row;
    ++row;
  }
  EXPECT_EQ(row, states.size());
}

}  // namespace
