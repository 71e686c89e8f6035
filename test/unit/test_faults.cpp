// Injected faults (sim side) and the flight software's fault detection, isolation and
// accommodation (beyond the report). Expected numbers are closed-form (pseudo-inverse
// identities, persistence counts) or derived from the configured hardware (jet torques,
// gyro noise), stated next to each check.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/fsw/fault_detection.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/plant/faults.h"

using namespace adcs;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Configured {
  MapParamSource source = loadConfigDirectory(ADCS_CONFIG_DIR);
  PlantConfig plant = loadPlantConfig(source);
  OnboardConfig flight = loadOnboardConfig(source);
};

Configured config() { return Configured{}; }

void expectThrowsNaming(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    FAIL() << "expected std::invalid_argument naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ fault specifications
TEST(FaultSpec, ParsesEveryKindAndRoundTripsTheName) {
  const Fault w = parseFault("wheel_failed unit=2 start=4000 duration=600");
  EXPECT_EQ(w.kind, FaultKind::WHEEL_FAILED);
  EXPECT_EQ(w.unit, 2);
  EXPECT_DOUBLE_EQ(w.start_s, 4000.0);
  EXPECT_DOUBLE_EQ(w.duration_s, 600.0);
  const Fault g = parseFault("gyro_bias_step start=10 bias_deg_s=0.1,-0.2,0.3");
  EXPECT_TRUE(std::isinf(g.duration_s));  // no duration: to the end of the run
  EXPECT_NEAR(g.bias_rad_s.y(), -0.2 * kDegToRad, 1e-15);
  for (FaultKind k : {FaultKind::JET_STUCK_OFF, FaultKind::JET_STUCK_ON, FaultKind::WHEEL_FAILED,
                      FaultKind::STAR_TRACKER_BLACKOUT, FaultKind::GYRO_BIAS_STEP}) {
    EXPECT_EQ(faultKindFromName(faultKindName(k)), k);
  }
  EXPECT_EQ(parseFault("jet_stuck_on unit=3 start=5").describe(),
            "jet_stuck_on jet_3 from 5.0 s to the end");
}

TEST(FaultSpec, RejectsBadSpecificationsNamingTheField) {
  expectThrowsNaming([] { parseFault("wheel_melted unit=1 start=0"); }, "kind");
  expectThrowsNaming([] { parseFault("wheel_failed start=0"); }, "unit");
  expectThrowsNaming([] { parseFault("wheel_failed unit=5 start=0"); }, "unit");
  expectThrowsNaming([] { parseFault("star_tracker_blackout unit=1 start=0"); }, "unit");
  expectThrowsNaming([] { parseFault("star_tracker_blackout duration=3"); }, "start");
  expectThrowsNaming([] { parseFault("star_tracker_blackout start=-1"); }, "start_s");
  expectThrowsNaming([] { parseFault("star_tracker_blackout start=1 duration=0"); }, "duration_s");
  expectThrowsNaming([] { parseFault("star_tracker_blackout start=abc"); }, "start");
  expectThrowsNaming([] { parseFault("gyro_bias_step start=1 bias_deg_s=1,2"); }, "bias_deg_s");
  expectThrowsNaming([] { parseFault("gyro_bias_step start=1 bias=1"); }, "unknown key");
}

TEST(FaultSchedule, AppliesActuatorFaultsOverTheHalfOpenWindowOnly) {
  FaultSchedule s;
  s.add(parseFault("jet_stuck_on unit=1 start=10 duration=5"));
  s.add(parseFault("jet_stuck_off unit=2 start=10"));
  s.add(parseFault("wheel_failed unit=4 start=12"));
  ActuatorCommand u;
  u.jet_on = {false, true, true, false};
  u.h_dot_rw_Nm = Vec4(1e-4, 2e-4, 3e-4, 4e-4);
  const ActuatorCommand before = s.applyToActuators(u, 9.99);
  EXPECT_EQ(before.jet_on, u.jet_on);
  const ActuatorCommand during = s.applyToActuators(u, 12.0);
  EXPECT_EQ(during.jet_on, (std::array<bool, 4>{true, false, true, false}));
  EXPECT_EQ(during.h_dot_rw_Nm, Vec4(1e-4, 2e-4, 3e-4, 0.0));
  const ActuatorCommand after = s.applyToActuators(u, 15.0);  // [10, 15): jet 1 released
  EXPECT_FALSE(after.jet_on[0]);
  EXPECT_FALSE(after.jet_on[1]);
  EXPECT_EQ(s.activeAt(15.0).size(), 2U);
}

TEST(FaultSchedule, SensorFaults) {
  FaultSchedule s({parseFault("star_tracker_blackout start=100 duration=50"),
                   parseFault("gyro_bias_step start=0 bias_deg_s=1,0,0"),
                   parseFault("gyro_bias_step start=20 duration=10 bias_deg_s=0,0,2")});
  EXPECT_FALSE(s.starTrackerBlackout(99.9));
  EXPECT_TRUE(s.starTrackerBlackout(100.0));
  EXPECT_FALSE(s.starTrackerBlackout(150.0));
  EXPECT_TRUE(s.gyroBias_rad_s(25.0).isApprox(Vec3(1, 0, 2) * kDegToRad));
  EXPECT_TRUE(s.gyroBias_rad_s(30.0).isApprox(Vec3(1, 0, 0) * kDegToRad));
}

TEST(FaultSchedule, LoadedFromTheMissionSectionWithTheEntryNamed) {
  MapParamSource src = loadConfigDirectory(ADCS_CONFIG_DIR);
  src.set("mission/faults", std::vector<std::string>{"star_tracker_blackout start=10 duration=5"});
  EXPECT_EQ(loadPlantConfig(src).mission.faults.faults().size(), 1U);
  src.set("mission/faults",
          std::vector<std::string>{"star_tracker_blackout start=1", "jet_stuck_on start=3"});
  try {
    loadPlantConfig(src);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mission/faults"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("entry 1"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ accommodation
TEST(Accommodation, JetSelectionKeepsAStuckOpenJetOpenAndIsOptimalAmongThoseCombinations) {
  const JetSelector sel(config().plant.jets);
  for (const Vec3& T : {Vec3(0, 0, 0), Vec3(1e-4, -3e-4, 2e-4), Vec3(-5e-4, 0, 0)}) {
    const JetSelection s = sel.select(T, 0b0010U);
    EXPECT_TRUE(s.on[1]);
    for (unsigned m = 0; m < 16; ++m) {  // brute force over the combinations with jet 2
      if ((m & 0b0010U) != 0U) {
        EXPECT_LE(s.residual_Nm, (T - sel.combinationTorque_B(m)).norm() + 1e-15);
      }
    }
  }
  // All four open is a pure couple-free set (report table 7 symmetry): a stuck-open jet can
  // be balanced exactly when no torque is wanted.
  EXPECT_LT(sel.select(Vec3::Zero(), 0b0010U).torque_B.norm(), 1e-15);
}

TEST(Accommodation, FailedWheelIsNeverCommandedAndTheOthersDeliverEq14Exactly) {
  const Configured& c = config();
  Allocator a(c.plant.jets, c.plant.wheels, c.plant.spacecraft.inertia_B, c.flight.allocation);
  a.setWheelFailed(2);
  AllocatorInput in;
  in.config = ActuatorConfig::kWheelsAndJets;
  in.T_c_B = Vec3(2e-5, -1e-5, 3e-5);
  in.dt_s = 0.1;
  const AllocatorOutput out = a.allocate(in);
  EXPECT_EQ(out.h_dot_rw_Nm(1), 0.0);
  EXPECT_EQ(out.jets_open, 0);
  // w = 0: eq. (14) asks -A h_dot = T_c, which three wheels in general position still meet.
  EXPECT_LT((-c.plant.wheels.A_rw * out.h_dot_rw_Nm - in.T_c_B).norm(), 1e-15);
  in.desaturating = true;
  in.h_rw_Nms = Vec4(1e-3, 2e-3, -1e-3, 5e-4);
  EXPECT_EQ(a.allocate(in).h_dot_rw_Nm(1), 0.0);  // the failed wheel's momentum cannot be dumped
  a.setWheelFailed(4);                            // two left do not span 3-D: the jets take over
  EXPECT_FALSE(a.wheelsUsable());
  in.desaturating = false;
  in.T_c_B = Vec3(4e-4, 0, 0);
  const AllocatorOutput jets = a.allocate(in);
  EXPECT_EQ(jets.h_dot_rw_Nm, Vec4::Zero());
  EXPECT_GT(jets.jets_open, 0);
  expectThrowsNaming([&] { a.setWheelFailed(0); }, "unit");
  expectThrowsNaming([&] { a.setJetStuckOn(5); }, "unit");
}

TEST(Accommodation, AStuckOpenJetClosesTheLatchValveOrIsBalanced) {
  const Configured& c = config();
  AllocatorInput in;
  in.config = ActuatorConfig::kJets;  // jets asked for a torque: with the valve shut, wheels
  in.T_c_B = Vec3(1e-5, 0, 0);
  in.dt_s = 0.1;
  ASSERT_TRUE(c.plant.jets.latch_valve);  // config/actuators.yaml
  Allocator a(c.plant.jets, c.plant.wheels, c.plant.spacecraft.inertia_B, c.flight.allocation);
  a.setJetStuckOn(3);
  EXPECT_TRUE(a.latchValveClosed());
  const AllocatorOutput out = a.allocate(in);
  EXPECT_FALSE(out.latch_valve_open);
  EXPECT_EQ(out.jets_open, 0);
  EXPECT_EQ(out.propellant_rate_kg_s, 0.0);
  // The wheels deliver the torque instead (eq. 14 at rest: A h_dot = -T_c).
  EXPECT_LT((c.plant.wheels.A_rw * out.h_dot_rw_Nm + in.T_c_B).norm(), 1e-12);
  // Without a latch valve the stuck jet is counted in every selection, balanced by others.
  JetSet no_valve = c.plant.jets;
  no_valve.latch_valve = false;
  Allocator b(no_valve, c.plant.wheels, c.plant.spacecraft.inertia_B, c.flight.allocation);
  b.setJetStuckOn(3);
  EXPECT_FALSE(b.latchValveClosed());
  in.config = ActuatorConfig::kWheelsAndJets;  // wheels work; jets were not needed
  const AllocatorOutput open = b.allocate(in);
  EXPECT_TRUE(open.latch_valve_open);
  EXPECT_TRUE(open.jet_on[2]);
  EXPECT_NEAR(open.propellant_rate_kg_s, open.jets_open * c.plant.jets.massFlowPerJet_kg_s(),
              1e-18);
}

TEST(Accommodation, AStuckClosedJetIsNeverSelectedAgain) {
  const Configured& c = config();
  Allocator a(c.plant.jets, c.plant.wheels, c.plant.spacecraft.inertia_B, c.flight.allocation);
  a.setJetStuckOff(2);
  EXPECT_TRUE(a.jetsStuckOff()[1]);
  EXPECT_FALSE(a.latchValveClosed());
  AllocatorInput in;
  in.dt_s = 0.1;
  int fired = 0;
  // Jets-only requests (nearest and damping selections) and desaturations over a grid of
  // torques, rates and wheel momenta: jet 2 never opens, the others still do.
  for (int i = 0; i < 27; ++i) {
    const Vec3 v(i % 3 - 1.0, (i / 3) % 3 - 1.0, i / 9 - 1.0);
    in.T_c_B = 6e-4 * v;
    in.omega_BN_B = -0.05 * v;
    in.h_rw_Nms = 5e-3 * Vec4(v(0), v(1), v(2), -v(0));
    for (const bool damping : {false, true}) {
      in.config = ActuatorConfig::kJets;
      in.damping = damping;
      in.desaturating = false;
      const AllocatorOutput jets = a.allocate(in);
      EXPECT_FALSE(jets.jet_on[1]) << i;
      fired += jets.jets_open;
      in.config = ActuatorConfig::kWheelsAndJets;
      in.desaturating = true;
      EXPECT_FALSE(a.allocate(in).jet_on[1]) << i;
    }
  }
  EXPECT_GT(fired, 0);
  expectThrowsNaming([&] { a.setJetStuckOff(0); }, "unit");
}

// ------------------------------------------------------------------ detection
// The residual a constant unmodelled torque leaves through the momentum residual's lag
// (MomentumResidual: r_k = r_{k-1} + K dt (T_u - r_{k-1}), K dt = 0.2 with the configured
// gain of 2 /s and the 0.1 s tick).
struct LaggedResidual {
  double a;
  Vec3 r = Vec3::Zero();
  const Vec3& step(const Vec3& T_u) { return r += a * (T_u - r); }
};

constexpr std::array<bool, 4> kNoJets{};

TEST(StuckJetDetector, IsolatesAStuckOpenJetAfterExactlyThePersistenceAndIgnoresSmallResiduals) {
  const Configured& c = config();
  const FaultDetectionParams& p = c.flight.fault_detection;
  const double dt = c.plant.control_period_s;
  const long n = std::lround(p.persistence_s / dt);
  StuckJetDetector d(c.plant.jets, p, dt);
  double smallest = kInf;
  for (int j = 0; j < 4; ++j) smallest = std::min(smallest, c.plant.jets.torque_B.col(j).norm());
  EXPECT_DOUBLE_EQ(d.threshold_Nm(), p.stuck_jet_torque_fraction * smallest);
  // A residual within its bound plus the threshold is quiet, however long.
  for (int k = 0; k < 1000; ++k) {
    EXPECT_FALSE(d.update(Vec3(3.5e-4, -2e-5, 1e-5), 3.0e-4, kNoJets, true).has_value());
  }
  EXPECT_FALSE(d.faultDetected());
  // Jet 4's torque (90 % of it) with no jet commanded: isolated as stuck open after exactly
  // persistence_s, the first tick above the threshold included.
  const Vec3 T4 = c.plant.jets.torque_B.col(3);
  for (long k = 1; k < n; ++k) EXPECT_FALSE(d.update(T4 * 0.9, 1e-6, kNoJets, true)) << k;
  const auto isolated = d.update(T4 * 0.9, 1e-6, kNoJets, true);
  ASSERT_TRUE(isolated.has_value());
  EXPECT_EQ(isolated->unit, 4);
  EXPECT_EQ(isolated->kind, FaultDeclaration::Kind::kJetStuckOpen);
  EXPECT_FALSE(d.pending());
  EXPECT_TRUE(d.faultDetected());
  EXPECT_FALSE(d.update(T4, 1e-6, kNoJets, true).has_value());  // reported once
  EXPECT_THROW(d.update(Vec3(std::nan(""), 0, 0), 0.0, kNoJets, true), std::invalid_argument);
  EXPECT_THROW(d.update(T4, -1.0, kNoJets, true), std::invalid_argument);
}

// The one owner of the fault verdicts: FaultMonitor states typed verdicts (unit, kind, time)
// that the mode manager and the allocator both read; the allocator applies each once, a
// restarted one every latched verdict. Persistence: persistence_s / dt = 10 ticks
// (config/allocation.yaml).
TEST(FaultMonitor, StatesTypedVerdictsThatTheAllocatorAppliesOnce) {
  const Configured& c = config();
  const double dt = c.plant.control_period_s;
  const long n = std::lround(c.flight.fault_detection.persistence_s / dt);
  FaultMonitor m(c.flight.jets, c.flight.fault_detection, dt);
  ActuatorCommand none;  // nothing commanded, valve open
  // Jet 1 stuck open from t = 0: the residual follows its torque through its lag
  // (MomentumResidual, step min(1, K dt) per tick).
  const Vec3 T1 = c.flight.jets.torque_B.col(0);
  const double lag = std::min(1.0, c.flight.fault_detection.residual_gain_1_s * dt);
  Vec3 r = Vec3::Zero();
  long detected_at = -1, k = 0;
  FaultStatus s;
  for (; k < 5 * n && s.declared.empty(); ++k) {
    r += lag * (T1 - r);
    s = m.update(k * dt, r, 1e-6, Vec4::Zero(), &none);
    if (s.jet_fault_detected && detected_at < 0) detected_at = k;
  }
  // Detected after persistence_s of a high residual, isolated no earlier.
  ASSERT_GE(detected_at, n - 1);
  ASSERT_EQ(s.declared.size(), 1u);
  EXPECT_GE(k - 1, detected_at);
  EXPECT_EQ(s.declared[0].kind, FaultDeclaration::Kind::kJetStuckOpen);
  EXPECT_EQ(s.declared[0].unit, 1);
  EXPECT_DOUBLE_EQ(s.declared[0].t_s, (k - 1) * dt);
  EXPECT_DOUBLE_EQ(s.declared[0].residual_Nm, r.norm());
  EXPECT_TRUE(s.jet_stuck_open[0]);
  EXPECT_EQ(std::string(toString(s.declared[0].kind)), "jet_stuck_on");
  // Latched, declared once.
  const FaultStatus later = m.update(k * dt, T1, 1e-6, Vec4::Zero(), &none);
  EXPECT_TRUE(later.declared.empty());
  EXPECT_TRUE(later.jet_stuck_open[0] && later.jet_fault_detected);

  // The allocator applies the verdict once, with what it did; a second allocator that joins
  // later (a respawn) applies the latched verdict from the state alone.
  AllocatorStage first(c.flight), joined(c.flight);
  TorqueCommand cmd;
  AttitudeEstimate e;
  WheelMeasurement w;
  const AllocatorStageOutput a = first.update(0, cmd, e, w, s);
  ASSERT_EQ(a.fault_events.size(), 1u);
  EXPECT_NE(a.fault_events[0].text.find("jet_1 isolated as stuck open"), std::string::npos);
  EXPECT_NE(a.fault_events[0].text.find("latch valve closed"), std::string::npos);  // a valve
  EXPECT_TRUE(first.update(1, cmd, e, w, later).fault_events.empty());
  const AllocatorStageOutput b = joined.update(5, cmd, e, w, later);
  ASSERT_EQ(b.fault_events.size(), 1u);
  EXPECT_NE(b.fault_events[0].text.find("declared earlier"), std::string::npos);
  EXPECT_TRUE(joined.allocator().latchValveClosed());
}

TEST(FaultMonitor, AFailedWheelIsTestedAgainstThePreviousTicksCommandOnly) {
  const Configured& c = config();
  const double dt = c.plant.control_period_s;
  const long n = std::lround(c.flight.fault_detection.persistence_s / dt);
  FaultMonitor m(c.flight.jets, c.flight.fault_detection, dt);
  ActuatorCommand u;
  u.h_dot_rw_Nm = Vec4(1e-4, 0, 0, 0);  // wheel 1 asked for 1e-4 N m; its momentum stays put
  // Without the previous command (nullptr) nothing is tested, however long.
  for (long k = 0; k < 3 * n; ++k) m.update(k * dt, Vec3::Zero(), 0.0, Vec4::Zero(), nullptr);
  EXPECT_FALSE(m.status().wheel_failed[0]);
  std::optional<FaultDeclaration> declared;
  for (long k = 3 * n; k < 5 * n && !declared; ++k) {
    const FaultStatus& s = m.update(k * dt, Vec3::Zero(), 0.0, Vec4::Zero(), &u);
    if (!s.declared.empty()) declared = s.declared[0];
  }
  ASSERT_TRUE(declared.has_value());
  EXPECT_EQ(declared->kind, FaultDeclaration::Kind::kWheelFailed);
  EXPECT_EQ(declared->unit, 1);
  // Tested from the first tick with a command (the momenta of the tick before are known):
  // the n-th miss in a row declares it.
  EXPECT_NEAR(declared->t_s, (4 * n - 1) * dt, 1e-9);
  EXPECT_TRUE(m.status().wheel_failed[0]);
  EXPECT_FALSE(m.status().jet_fault_detected);
}

// The report's jets come in pairs whose torques are opposite but for the small roll part
// (table 7: jet 4 = jet 2 mirrored through the x axis, T_4 = (T_2x, -T_2y, -T_2z)), so while
// jet 2 fires, jet 2 stuck closed (-T_2) and jet 4 stuck open (+T_4) leave the same residual
// within the match tolerance. Detected at once, isolated only when the commands tell them
// apart: once the jets stop (SAFE), a stuck-closed jet's residual decays through the lag,
// a stuck-open one's stays.
TEST(StuckJetDetector, AStuckClosedJetIsToldFromItsMirrorStuckOpenByTheCommands) {
  const Configured& c = config();
  const FaultDetectionParams& p = c.flight.fault_detection;
  const double dt = c.plant.control_period_s;
  const Mat34& T = c.plant.jets.torque_B;
  ASSERT_LT((-T.col(1) - T.col(3)).norm(), p.stuck_jet_torque_fraction * T.col(3).norm());
  const std::array<bool, 4> jet2{false, true, false, false};
  for (const bool stuck_open_4 : {false, true}) {
    StuckJetDetector d(c.plant.jets, p, dt);
    LaggedResidual r{p.residual_gain_1_s * dt};
    for (int k = 0; k < 100; ++k) d.update(r.step(Vec3::Zero()), 1e-6, jet2, true);  // healthy
    // 5 s of jet 2 commanded with the fault: detected, not isolated (ambiguous).
    const Vec3 T_u = stuck_open_4 ? Vec3(T.col(3)) : Vec3(-T.col(1));
    for (int k = 0; k < 50; ++k) {
      EXPECT_FALSE(d.update(r.step(T_u), 1e-6, jet2, true).has_value()) << k;
    }
    EXPECT_TRUE(d.faultDetected());
    // The jets stop: within 1 s plus the lag the commands decide.
    std::optional<JetFault> f;
    for (int k = 0; k < 30 && !f; ++k) {
      f = d.update(r.step(stuck_open_4 ? Vec3(T.col(3)) : Vec3::Zero()), 1e-6, kNoJets, true);
    }
    ASSERT_TRUE(f.has_value()) << stuck_open_4;
    EXPECT_EQ(f->unit, stuck_open_4 ? 4 : 2);
    EXPECT_EQ(f->kind, stuck_open_4 ? FaultDeclaration::Kind::kJetStuckOpen
                                    : FaultDeclaration::Kind::kJetStuckClosed);
    if (stuck_open_4) continue;
    // A second fault later, jet 1 stuck open with no jet commanded: found in the same way.
    for (int k = 0; k < 50; ++k) d.update(r.step(Vec3::Zero()), 1e-6, kNoJets, true);
    std::optional<JetFault> g;
    for (int k = 0; k < 30 && !g; ++k) g = d.update(r.step(T.col(0)), 1e-6, kNoJets, true);
    ASSERT_TRUE(g.has_value());
    EXPECT_EQ(g->unit, 1);
    EXPECT_EQ(g->kind, FaultDeclaration::Kind::kJetStuckOpen);
  }
}

TEST(StuckJetDetector, AnUnmatchedLargeResidualIsAFaultWithoutIsolation) {
  const Configured& c = config();
  StuckJetDetector d(c.plant.jets, c.flight.fault_detection, 0.1);
  const Vec3 big = c.plant.jets.torque_B.col(0).cross(c.plant.jets.torque_B.col(1)).normalized() *
                   2.0 * d.threshold_Nm();
  for (int k = 0; k < 100; ++k) d.update(big, 0.0, kNoJets, true);
  EXPECT_TRUE(d.faultDetected());
  EXPECT_EQ(d.fault().unit, 0);
  // Detection alone (the mode manager's) latches on the same tick as the allocator's.
  StuckJetDetector m(c.plant.jets, c.flight.fault_detection, 0.1);
  for (int k = 0; k < 100; ++k) m.detect(big, 0.0);
  EXPECT_TRUE(m.faultDetected());
}

// The momentum residual of a rigid body (closed forms, Euler's equation
// J w_dot = T_p + T_u - w x J w): a constant unmodelled torque T_u on a body at rest shows
// through the first-order lag, r(t) = T_u (1 - exp(-K t)) in continuous time; with the
// explicit tick it is r_k = T_u (1 - (1 - K dt)^k). Nothing unmodelled: r stays 0 to round-off
// even while the body spins and the delivered torque changes.
TEST(MomentumResidual, ShowsAnUnmodelledTorqueThroughItsLagAndNothingElse) {
  const Configured& c = config();
  FaultDetectionParams p = c.flight.fault_detection;
  const Mat3 J = c.plant.spacecraft.inertia_B;
  const double dt = 0.1, K = p.residual_gain_1_s;
  const Vec3 T_u(2e-4, -1e-4, 5e-4);
  // The truth steps with the residual's own rule (the gyroscopic term at the tick's mean rate,
  // solved by fixed point), so that the model is exactly the residual's and only T_u is not.
  const auto step = [&J, dt](const Vec3& w0, const Vec3& T) {
    Vec3 w1 = w0;
    for (int i = 0; i < 30; ++i) {
      const Vec3 wm = 0.5 * (w0 + w1);
      w1 = w0 + dt * J.inverse() * (T - wm.cross(J * wm));
    }
    return w1;
  };
  MomentumResidual r(J, p);
  Vec3 w = Vec3::Zero();
  r.update(w, Vec3::Zero(), dt);
  for (int k = 1; k <= 30; ++k) {
    w = step(w, T_u);
    r.update(w, Vec3::Zero(), dt);
    const Vec3 expected = T_u * (1.0 - std::pow(1.0 - K * dt, k));
    EXPECT_LT((r.residual_B() - expected).norm(), 1e-9 + 1e-6 * T_u.norm()) << k;
  }
  // A spinning body driven by a known torque: exact Euler steps of the on-board model.
  MomentumResidual quiet(J, p);
  Vec3 omega(0.2, -0.1, 0.15);
  quiet.update(omega, Vec3::Zero(), dt);
  for (int k = 0; k < 200; ++k) {
    const Vec3 T_p(1e-3 * std::sin(0.1 * k), 5e-4, -2e-4 * (k % 7));
    omega = step(omega, T_p);
    quiet.update(omega, T_p, dt);
  }
  EXPECT_LT(quiet.residual_B().norm(), 1e-12);
  EXPECT_THROW(MomentumResidual(-J, p), std::invalid_argument);
  EXPECT_THROW(r.update(Vec3(std::nan(""), 0, 0), Vec3::Zero(), dt), std::invalid_argument);
}

// The bound is the model error the on-board inertia and torque can carry (fault_detection.h):
// ||dJ|| |w|^2 + (f + ||dJ|| / J_min) |T_p|, through the residual's lag. Held inputs: it
// converges to that value. Checked against a true inertia whose principal axes are misknown
// by 4 deg about y (dJ = R J R^T - J, J of the report): the residual it sees stays inside.
TEST(MomentumResidual, TheBoundCoversAnInertiaMisknownByItsUncertainty) {
  const Configured& c = config();
  const FaultDetectionParams& p = c.flight.fault_detection;
  ASSERT_GT(p.inertia_uncertainty_kgm2, 0.0);
  const Mat3 J = c.plant.spacecraft.inertia_B;
  const double a = 4.0 * M_PI / 180.0, dt = 0.01;
  Mat3 R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  const Mat3 J_true = R * J * R.transpose();
  ASSERT_LE((J_true - J).norm(), p.inertia_uncertainty_kgm2);  // Frobenius >= spectral norm
  MomentumResidual r(J, p);
  Vec3 w(0.35, -0.1, 0.2);             // 20 deg/s of a tumble
  const Vec3 T_p(1.5e-3, 0.0, -7e-4);  // jets firing
  r.update(w, Vec3::Zero(), dt);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {  // 10 s of the true dynamics, RK4
    auto f = [&](const Vec3& x) { return Vec3(J_true.inverse() * (T_p - x.cross(J_true * x))); };
    const Vec3 k1 = f(w), k2 = f(w + 0.5 * dt * k1), k3 = f(w + 0.5 * dt * k2), k4 = f(w + dt * k3);
    w += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    r.update(w, T_p, dt);
    if (k > 300) worst = std::max(worst, r.residual_B().norm() / r.bound_Nm());
  }
  EXPECT_LT(worst, 1.0) << "the residual leaves its bound";
  EXPECT_GT(worst, 0.05) << "the model error is not seen at all";
}

TEST(WheelFailureDetector, FollowsTheCommandOrDeclaresTheWheelFailed) {
  const Configured c;
  const FaultDetectionParams& p = c.flight.fault_detection;
  const double dt = 0.1;
  const long n = std::lround(p.persistence_s / dt);
  WheelFailureDetector d(p, dt);
  Vec4 h = Vec4::Zero();
  const Vec4 cmd(1e-4, -2e-4, 5e-7, 3e-4);  // wheel 3 below wheel_min_torque_nm: not tested
  for (int k = 0; k < 50; ++k) {
    EXPECT_FALSE(d.update(h).has_value());
    d.commanded(cmd);
    h += cmd * dt;
  }
  long declared_after = -1;
  for (long k = 0; k < 3 * n && declared_after < 0; ++k) {
    const auto w = d.update(h);
    if (w) {
      EXPECT_EQ(*w, 2);
      declared_after = k + 1;
    }
    d.commanded(cmd);
    Vec4 step = cmd * dt;
    step(1) = 0.0;  // wheel 2 gives no torque from here on
    h += step;
  }
  // The first update after the failure sees the first missed tick; n misses declare it.
  EXPECT_EQ(declared_after, n + 1);
  EXPECT_TRUE(d.failed()[1]);
  EXPECT_FALSE(d.failed()[2]);
}

// ------------------------------------------------------------------ whole mission
struct FaultRun {
  std::vector<TickRecord> ticks;
  std::vector<std::pair<double, std::string>> events;
};

FaultRun runWithFaults(const std::vector<std::string>& specs, double duration_s,
                       ActuatorConfig actuators = ActuatorConfig::kWheelsAndJets) {
  const Configured c;
  PlantConfig plant = c.plant;
  for (const auto& s : specs) plant.mission.faults.add(parseFault(s));
  MissionSimulation sim(plant, c.flight, actuators);
  FaultRun run;
  const long ticks = std::lround(duration_s / sim.controlPeriod_s());
  for (long k = 0; k < ticks; ++k) {
    TickRecord r = sim.tick();
    for (const auto& e : r.fault_events) run.events.emplace_back(r.t_s, e.text);
    r.fault_events.clear();
    run.ticks.push_back(std::move(r));
  }
  return run;
}

// The default mission reaches Sun pointing at 2670.6 s (adcs_sim seed 1): the faults below
// strike during Sun pointing.
TEST(MissionFaults, NoFaultMeansNoDetection) {
  const FaultRun run = runWithFaults({}, 4000.0);
  EXPECT_TRUE(run.events.empty());
  for (const auto& r : run.ticks) ASSERT_NE(r.command.mode, Mode::SAFE) << r.t_s;
}

TEST(MissionFaults, StuckOpenJetGoesSafeClosesTheValveAndPointsAtTheSun) {
  const FaultRun run = runWithFaults({"jet_stuck_on unit=2 start=2800"}, 4000.0);
  double t_safe = kInf;
  for (const auto& r : run.ticks) {
    if (r.command.mode == Mode::SAFE) t_safe = std::min(t_safe, r.t_s);
  }
  // The momentum residual follows the jet's torque with its 0.5 s lag and needs persistence_s
  // (1 s) above the threshold: SAFE within 2 s of the fault (measured 1.1 s), the jet
  // isolated within 2 s too (measured 1.5 s), and the latch valve closed with it.
  EXPECT_GT(t_safe, 2800.0);
  EXPECT_LT(t_safe, 2802.0);
  ASSERT_EQ(run.events.size(), 1U);
  EXPECT_NE(run.events[0].second.find("jet_2 isolated"), std::string::npos);
  EXPECT_NE(run.events[0].second.find("latch valve closed"), std::string::npos);
  EXPECT_LT(run.events[0].first, 2802.0);
  const double t_closed = run.events[0].first;
  const double burnt_at_close = run.ticks[std::lround(t_closed * 10.0)].truth.propellant_used_kg;
  for (const auto& r : run.ticks) {
    if (r.t_s > t_closed + 0.1) {
      // No jet fires again, the stuck one included: not one gram more.
      ASSERT_FALSE(r.actuators.latch_valve_open) << r.t_s;
      for (bool on : r.applied.jet_on) ASSERT_FALSE(on) << r.t_s;
      ASSERT_EQ(r.truth.propellant_used_kg, burnt_at_close) << r.t_s;
    }
    // Sun on the panel normal within one degree from 300 s after the fault (measured 0.073
    // deg at +300 s), the wheels well below their limit.
    if (r.t_s > 3100.0) {
      ASSERT_EQ(r.command.target, PointingTarget::SUN) << r.t_s;
      ASSERT_LT(r.true_error_angle_rad * kRadToDeg, 1.0) << r.t_s;
      ASSERT_LT(r.truth.h_rw_Nms.cwiseAbs().maxCoeff(),
                0.5 * config().plant.wheels.max_momentum_Nms)
          << r.t_s;
    }
  }
}

// The README's two injections at once (a wheel failure and a gyro bias step at 3000 s): the
// bias step used to hide the failure for 600-700 s. The null-space probe (allocation.yaml)
// keeps every wheel commanded, so rw_2 is declared within persistence_s either way.
TEST(MissionFaults, AWheelFailureIsDeclaredWithinSecondsEvenWithABiasStep) {
  for (const auto& specs : {std::vector<std::string>{"wheel_failed unit=2 start=3000"},
                            std::vector<std::string>{"wheel_failed unit=2 start=3000",
                                                     "gyro_bias_step start=3000 "
                                                     "bias_deg_s=0.05,0,0"}}) {
    const FaultRun run = runWithFaults(specs, 3020.0);
    ASSERT_EQ(run.events.size(), 1U) << specs.size();
    EXPECT_NE(run.events[0].second.find("rw_2 declared failed"), std::string::npos);
    EXPECT_LT(run.events[0].first, 3002.0) << specs.size();  // measured 3001.0 s in both
  }
}

TEST(MissionFaults, FailedWheelIsDeclaredAndTheThreeOthersKeepThePointing) {
  const FaultRun run = runWithFaults({"wheel_failed unit=2 start=2700"}, 4000.0);
  ASSERT_EQ(run.events.size(), 1U);
  EXPECT_NE(run.events[0].second.find("rw_2"), std::string::npos);
  EXPECT_LT(run.events[0].first, 2705.0);
  const double h2 = run.ticks[27000].truth.h_rw_Nms(1);
  std::vector<double> errors;
  for (const auto& r : run.ticks) {
    if (r.t_s >= 2700.0) {  // zero torque: h kept
      ASSERT_EQ(r.truth.h_rw_Nms(1), h2) << r.t_s;
    }
    if (r.t_s >= 2800.0) errors.push_back(r.true_error_angle_rad * kRadToDeg);
    if (r.t_s >= 2705.0) {
      ASSERT_EQ(r.actuators.h_dot_rw_Nm(1), 0.0) << r.t_s;
    }
  }
  // Measured 0.044 deg mean, 0.056 deg p95 after the reallocation (nominal Sun pointing:
  // p95 0.12 deg over the mission); bound 0.2 deg everywhere after 100 s.
  for (double e : errors) ASSERT_LT(e, 0.2);
}

// SAFE by ground command (fsw/set_mode) during Sun pointing, no fault: the panel stays on the
// Sun and the propellant is bounded per orbit. With the wheels the jets fire only to dump
// momentum above 80 % of h_max (none in one orbit here); with the jets alone SAFE is Sun
// pointing with the jets' gains and no SUN <-> EARTH re-pointing (jets-only pointing costs
// 8.45 g per orbit of which 5.4 g are those re-pointings, docs/results.md (a)).
TEST(MissionFaults, CommandedSafeHoldsTheSunWithBoundedPropellant) {
  for (const ActuatorConfig act : {ActuatorConfig::kWheelsAndJets, ActuatorConfig::kJets}) {
    const Configured c;
    MissionSimulation sim(c.plant, c.flight, act);
    const double orbit = sim.orbitPeriod_s(), t_cmd = 3000.0;
    double burnt_at_cmd = 0.0, worst_late = 0.0, t = 0.0;
    bool commanded = false;
    while (t < t_cmd + orbit) {
      const TickRecord r = sim.tick();
      t = r.t_s;
      if (!commanded && t >= t_cmd) {
        ASSERT_EQ(r.command.mode, Mode::SUN_POINTING);
        ASSERT_TRUE(sim.modeStage().command(Mode::SAFE).accepted);
        commanded = true;
        burnt_at_cmd = r.truth.propellant_used_kg;
      }
      if (commanded && t > t_cmd + 600.0) {
        worst_late = std::max(worst_late, r.true_error_angle_rad * kRadToDeg);
      }
      if (commanded && t > t_cmd + 1.0) {
        ASSERT_EQ(r.command.mode, Mode::SAFE) << t;
      }
      if (t + sim.controlPeriod_s() >= t_cmd + orbit) {
        const double per_orbit_g = (r.truth.propellant_used_kg - burnt_at_cmd) * 1e3;
        RecordProperty(act == ActuatorConfig::kJets ? "jets_g_per_orbit" : "wheels_g_per_orbit",
                       std::to_string(per_orbit_g));
        // Bounds: wheels, no dump needed (measured 0 g); jets, the Sun-pointing limit cycle
        // without the re-pointings (measured 0.46 g): 1 g per orbit.
        EXPECT_LT(per_orbit_g, act == ActuatorConfig::kJets ? 1.0 : 0.01) << per_orbit_g;
      }
    }
    // Power-safe: the Sun within 15 deg of the panel normal (the report's power margin is
    // not stated; 15 deg keeps cos >= 0.97) 600 s after the command, in eclipse too.
    EXPECT_LT(worst_late, act == ActuatorConfig::kJets ? 15.0 : 1.0) << worst_late;
  }
}

TEST(MissionFaults, StarTrackerBlackoutPropagatesOnTheGyroAndRecovers) {
  const double t0 = 2700.0, T = 300.0;
  const FaultRun run = runWithFaults({"star_tracker_blackout start=2700 duration=300"}, 3100.0);
  // Gyro-only attitude error over T (sensors.yaml): bias |b| = sqrt(3) deg/h integrates to
  // |b| T = 0.144 deg, angle random walk 3 sigma = 3 x 0.15 deg/sqrt(h) x sqrt(T) = 0.13 deg,
  // plus the 0.05 deg (p95) of the last star fix: 0.33 deg.
  const double bound = std::sqrt(3.0) / 3600.0 * T + 3.0 * 0.15 * std::sqrt(T / 3600.0) + 0.05;
  double worst = 0.0, after_sum = 0.0;
  long after_n = 0;
  for (const auto& r : run.ticks) {
    if (r.t_s >= t0 && r.t_s < t0 + T) {
      ASSERT_FALSE(r.star_tracker.valid) << r.t_s;
      ASSERT_EQ(r.estimate.attitude_source, AttitudeSource::GYRO_PROPAGATION) << r.t_s;
      worst = std::max(worst, r.estimation_error_rad * kRadToDeg);
    }
    if (r.t_s >= t0 + T + 1.0) {
      ASSERT_EQ(r.estimate.attitude_source, AttitudeSource::STAR_TRACKER) << r.t_s;
    }
    if (r.t_s >= t0 + T + 1.0) {
      // Back on single star fixes: their own noise (nominal mean 0.020 deg, p95 0.055 deg,
      // adcs_sim seed 1), so a max below 0.2 deg and a mean below 0.05 deg.
      ASSERT_LT(r.estimation_error_rad * kRadToDeg, 0.2) << r.t_s;
      after_sum += r.estimation_error_rad * kRadToDeg;
      ++after_n;
    }
    ASSERT_NE(r.command.mode, Mode::SAFE);  // 300 s is inside attitude_loss_timeout_s
  }
  EXPECT_LT(worst, bound);  // measured 0.082 deg with the MEKF (0.145 with Wahba)
  // The blackout is really there: the error grows far past the star-fix level (MEKF nominal
  // p95 0.0073 deg, test_mekf_mission).
  EXPECT_GT(worst, 0.03);
  ASSERT_GT(after_n, 0);
  EXPECT_LT(after_sum / after_n,
            0.05);  // the blackout is really there: the error grows past star-fix noise
}

TEST(MissionFaults, GyroBiasStepAppearsInTheGyroOutput) {
  const FaultRun plain = runWithFaults({}, 2710.0);
  const FaultRun biased = runWithFaults({"gyro_bias_step start=2700 bias_deg_s=0.05,0,0"}, 2710.0);
  // Same truth and noise at the first biased tick (t = 2700 s): the outputs differ by the step.
  const Vec3 d = biased.ticks[27000].omega_gyro_B - plain.ticks[27000].omega_gyro_B;
  EXPECT_LT((d - Vec3(0.05, 0, 0) * kDegToRad).norm(), 1e-12);
  EXPECT_EQ(biased.ticks[26999].omega_gyro_B, plain.ticks[26999].omega_gyro_B);
}

TEST(ModeManagerResume, RestartDuringSunPointingResumesSunPointing) {
  const Configured& c = config();
  const double dt = c.plant.control_period_s;
  ModeManager m(c.flight.modes, c.flight.control, c.plant.spacecraft.inertia_B, c.plant.jets,
                c.plant.wheels, ActuatorConfig::kWheelsAndJets, c.flight.allocation, dt,
                OnboardGuidance(c.plant.orbit, c.plant.environment.sun,
                                MissionClock::fromIso8601(c.plant.epoch_utc)),
                Mode::DETUMBLE_COARSE, 0.0);
  OnboardGuidance g(c.plant.orbit, c.plant.environment.sun,
                    MissionClock::fromIso8601(c.plant.epoch_utc));
  AttitudeEstimate e;
  e.t_s = 3000.0;  // sunlit: the default mission Sun-points from 2670.6 s to past 4000 s
  const GuidanceSample s = g.at(e.t_s);
  ASSERT_TRUE(s.sunlit);
  e.attitude_valid = true;
  e.attitude_source = AttitudeSource::STAR_TRACKER;
  e.A_BN = s.A_SN;
  e.omega_BN_B = e.omega_gyro_B = Vec3(1e-4, 0, 0);  // the mode machine reads the gyro's
  const FaultStatus healthy;
  const Transition t = m.resume(e, Vec4::Zero(), healthy);
  EXPECT_EQ(t.to, Mode::SUN_POINTING);
  EXPECT_NE(t.reason.find("restarted"), std::string::npos);
  EXPECT_EQ(m.update(e, Vec4::Zero(), healthy).mode, Mode::SUN_POINTING);
  e.omega_BN_B = e.omega_gyro_B = Vec3(0.1, 0, 0);  // tumbling: detumble again
  EXPECT_EQ(m.resume(e, Vec4::Zero(), healthy).to, Mode::DETUMBLE_COARSE);
}

}  // namespace
