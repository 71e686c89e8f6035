// Mode machine (docs/architecture.md "Modes", docs/model.md "Control"): automatic table, commanded
// transitions, resume, configuration and the committed docs/modes.dot.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/fsw/mode_machine.h"

namespace adcs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr Mode DC = Mode::DETUMBLE_COARSE;
constexpr Mode DF = Mode::DETUMBLE_FINE;
constexpr Mode SLEW = Mode::SLEW;
constexpr Mode SUN = Mode::SUN_POINTING;
constexpr Mode EARTH = Mode::EARTH_POINTING;
constexpr Mode DESAT = Mode::DESATURATION;
constexpr Mode SAFE = Mode::SAFE;
constexpr ActuatorConfig kJ = ActuatorConfig::kJets;
constexpr ActuatorConfig kWJ = ActuatorConfig::kWheelsAndJets;

// Same values as config/control.yaml (report section 9, docs/model.md "Control").
MapParamSource modeSource() {
  MapParamSource s;
  s.set("control/modes/detumble_coarse_duration_s", 2500.0);
  s.set("control/modes/detumble_fine_duration_s", 60.0);
  s.set("control/modes/slew_done_deg", 2.0);
  s.set("control/modes/slew_settle_s", 20.0);
  s.set("control/modes/slew_max_rate_deg_s", 1.0);
  s.set("control/modes/desaturation_momentum_fraction", 0.8);
  s.set("control/modes/desaturation_max_duration_s", 300.0);
  s.set("control/modes/desaturation_momentum_settle_s", 0.0);
  s.set("control/modes/attitude_loss_timeout_s", 60.0);
  return s;
}

// The detumbling laws' cut-offs (config/control.yaml control/detumble), which the mode
// manager copies into ModeParams: 0.02 and 0.0007 rad/s.
constexpr double kCoarseCutoff = 0.02, kFineCutoff = 0.0007;

ModeParams params() {
  const MapParamSource s = modeSource();
  ModeParams p = loadModeParams(ParamReader(s, "control"));
  p.detumble_coarse_done_rad_s = kCoarseCutoff;
  p.detumble_fine_done_rad_s = kFineCutoff;
  return p;
}

// A quiet tick: low rate (below both detumbling cut-offs), valid attitude, 10 deg error (no
// slew end), no pericenter, low wheel momentum, wheels fitted.
ModeInputs tick(double t_s, bool sunlit = true) {
  ModeInputs in;
  in.t_s = t_s;
  in.omega_norm_rad_s = 0.0005;
  in.attitude_valid = true;
  in.error_angle_rad = 10.0 * kDegToRad;
  in.sunlit = sunlit;
  in.pericenter_crossed = false;
  in.wheel_momentum_fraction = 0.1;
  in.actuators = kWJ;
  return in;
}

ModeInputs lost(ModeInputs in) {
  in.attitude_valid = false;
  in.error_angle_rad = kNaN;
  return in;
}

// Ticks of `base` from t0 to t1 inclusive, every dt.
std::vector<ModeInputs> ramp(const ModeInputs& base, double t0, double t1, double dt) {
  std::vector<ModeInputs> out;
  const int n = static_cast<int>(std::lround((t1 - t0) / dt));
  for (int k = 0; k <= n; ++k) {
    ModeInputs in = base;
    in.t_s = t0 + k * dt;
    out.push_back(in);
  }
  return out;
}

std::vector<ModeInputs> operator+(std::vector<ModeInputs> a, const std::vector<ModeInputs>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Index of the table row that produced tr, -1 when none matches.
int rowOf(const Transition& tr) {
  const auto& table = ModeMachine::table();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].from == tr.from && table[i].to == tr.to && startsWith(tr.reason, table[i].reason))
      return static_cast<int>(i);
  }
  return -1;
}

// Run ticks; every tick but the last must be quiet. Returns the last tick's result.
std::optional<Transition> runTicks(ModeMachine& m, const std::vector<ModeInputs>& ticks,
                                   const std::string& what) {
  std::optional<Transition> last;
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    last = m.update(ticks[k]);
    if (last && k + 1 < ticks.size()) {
      ADD_FAILURE() << what << ": early transition at t = " << ticks[k].t_s << ": " << last->reason;
      return last;
    }
  }
  return last;
}

// ---------------------------------------------------------------------------------------
// Names and values

TEST(Modes, StableValuesAndNames) {
  // The ROS message uses these numbers (brief): 0..6 in this order.
  const std::vector<std::pair<Mode, std::string>> expected = {
      {DC, "DETUMBLE_COARSE"},   {DF, "DETUMBLE_FINE"},   {SLEW, "SLEW"}, {SUN, "SUN_POINTING"},
      {EARTH, "EARTH_POINTING"}, {DESAT, "DESATURATION"}, {SAFE, "SAFE"}};
  ASSERT_EQ(allModes().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(static_cast<int>(expected[i].first), static_cast<int>(i));
    EXPECT_EQ(allModes()[i], expected[i].first);
    EXPECT_EQ(modeName(expected[i].first), expected[i].second);
    EXPECT_EQ(modeFromName(expected[i].second), expected[i].first);
  }
  EXPECT_THROW(modeFromName("sun_pointing"), std::invalid_argument);
  EXPECT_THROW(modeFromName("POINTING"), std::invalid_argument);
  EXPECT_THROW(modeName(static_cast<Mode>(7)), std::invalid_argument);
}

TEST(Modes, PointingTargets) {
  // docs/model.md "Control": Sun pointing -> SUN frame, Earth pointing -> LVLH; slew and
  // desaturation aim at the target the eclipse state calls for.
  EXPECT_EQ(pointingTarget(SUN, false), PointingTarget::SUN);
  EXPECT_EQ(pointingTarget(EARTH, true), PointingTarget::LVLH);
  for (Mode m : {SLEW, DESAT}) {
    EXPECT_EQ(pointingTarget(m, true), PointingTarget::SUN);
    EXPECT_EQ(pointingTarget(m, false), PointingTarget::LVLH);
  }
  for (Mode m : {DC, DF}) EXPECT_EQ(pointingTarget(m, true), PointingTarget::NONE);
  // SAFE is power-safe: the panel normal to the Sun, in eclipse too (no re-pointing).
  for (bool sunlit : {true, false}) EXPECT_EQ(pointingTarget(SAFE, sunlit), PointingTarget::SUN);
}

// ---------------------------------------------------------------------------------------
// Configuration

TEST(ModeParams, ConfigFileValues) {
  MapParamSource src;
  loadYamlFile(std::string(ADCS_SOURCE_DIR) + "/config/control.yaml", src);
  const ModeParams p = loadModeParams(ParamReader(src, "control"));
  EXPECT_DOUBLE_EQ(p.detumble_coarse_duration_s, 2500.0);     // report 9.1
  EXPECT_DOUBLE_EQ(p.detumble_fine_duration_s, 60.0);         // report 9.1
  EXPECT_DOUBLE_EQ(p.slew_done_rad, 2.0 * kPi / 180.0);       // docs/model.md "Control"
  EXPECT_DOUBLE_EQ(p.slew_settle_s, 20.0);                    // docs/model.md "Control"
  EXPECT_DOUBLE_EQ(p.slew_max_rate_rad_s, kPi / 180.0);       // 1 deg/s, brief
  EXPECT_DOUBLE_EQ(p.desaturation_momentum_fraction, 0.8);    // docs/model.md "Actuators"
  EXPECT_DOUBLE_EQ(p.desaturation_max_duration_s, 1200.0);    // config choice
  EXPECT_DOUBLE_EQ(p.desaturation_momentum_settle_s, 200.0);  // config choice
  EXPECT_DOUBLE_EQ(p.attitude_loss_timeout_s, 60.0);          // config choice
}

TEST(ModeParams, InvalidValuesThrowNamingTheKey) {
  const std::vector<std::pair<std::string, MapParamSource::Value>> cases = {
      {"detumble_coarse_duration_s", -1.0},
      {"detumble_fine_duration_s", std::string("sixty")},
      {"slew_done_deg", 0.0},
      {"slew_done_deg", 181.0},
      {"slew_settle_s", -20.0},
      {"slew_max_rate_deg_s", 0.0},
      {"desaturation_momentum_fraction", 1.2},
      {"desaturation_momentum_fraction", 0.0},
      {"desaturation_max_duration_s", -30.0},
      {"attitude_loss_timeout_s", kNaN},
  };
  for (const auto& [name, value] : cases) {
    MapParamSource s = modeSource();
    s.set("control/modes/" + name, value);
    try {
      loadModeParams(ParamReader(s, "control"));
      ADD_FAILURE() << name << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("control/modes/" + name), std::string::npos) << e.what();
    }
  }
  MapParamSource s = modeSource();
  s.erase("control/modes/slew_settle_s");
  EXPECT_THROW(loadModeParams(ParamReader(s, "control")), ConfigError);
}

TEST(ModeParams, ConstructorValidates) {
  ModeParams p = params();
  p.desaturation_max_duration_s = 0.0;
  try {
    ModeMachine m(p, DC, 0.0);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("desaturation_max_duration_s"), std::string::npos);
  }
  p = params();
  p.slew_done_rad = -0.1;
  EXPECT_THROW(ModeMachine(p, DC, 0.0), std::invalid_argument);
  EXPECT_THROW(ModeMachine(params(), static_cast<Mode>(9), 0.0), std::invalid_argument);
  EXPECT_THROW(ModeMachine(params(), DC, kNaN), std::invalid_argument);
}

TEST(ModeMachine, TimeMustNotGoBackward) {
  ModeMachine m(params(), SUN, 10.0);
  EXPECT_THROW(m.update(tick(9.9)), std::invalid_argument);
  EXPECT_FALSE(m.update(tick(10.0)).has_value());
  EXPECT_THROW(m.update(tick(kNaN)), std::invalid_argument);
  EXPECT_THROW(m.command(SAFE, tick(5.0)), std::invalid_argument);
  EXPECT_EQ(m.mode(), SUN);
}

// ---------------------------------------------------------------------------------------
// Automatic table: every row fires with its guard true and not with it false.

struct RowCase {
  std::string name;
  Mode from;
  Mode to;
  std::function<ModeMachine()> prepare;  // a machine in `from`
  std::vector<ModeInputs> fire;          // guard true on the last tick only
  std::vector<ModeInputs> hold;          // guard false throughout
};

ModeInputs with(ModeInputs in, const std::function<void(ModeInputs&)>& f) {
  f(in);
  return in;
}

std::vector<RowCase> rowCases() {
  const ModeParams P = params();
  auto fresh = [P](Mode m) { return [P, m] { return ModeMachine(P, m, 0.0); }; };
  auto err = [](double deg) {
    return [deg](ModeInputs& in) { in.error_angle_rad = deg * kDegToRad; };
  };
  auto peri = [](ActuatorConfig a) {
    return [a](ModeInputs& in) {
      in.pericenter_crossed = true;
      in.actuators = a;
    };
  };
  auto frac = [](double f, ActuatorConfig a) {
    return [f, a](ModeInputs& in) {
      in.wheel_momentum_fraction = f;
      in.actuators = a;
    };
  };
  // A machine in DESATURATION entered on high momentum at t = 0 (fraction 0.9 > 0.8).
  auto momentumDesat = [P](bool sunlit) {
    return [P, sunlit] {
      ModeMachine m(P, sunlit ? SUN : EARTH, 0.0);
      ModeInputs in = tick(0.0, sunlit);
      in.wheel_momentum_fraction = 0.9;
      m.update(in);
      EXPECT_EQ(m.mode(), DESAT);
      return m;
    };
  };
  auto removedAt = [](double t, bool sunlit, bool removed) {
    ModeInputs in = tick(t, sunlit);
    in.momentum_removed = removed;
    return in;
  };
  std::vector<RowCase> c;
  // Report 9.1: 2500 s of coarse and 60 s of fine detumbling.
  c.push_back({"coarse done", DC, DF, fresh(DC), {tick(0), tick(2500.0)}, {tick(0), tick(2499.9)}});
  c.push_back({"fine done", DF, SLEW, fresh(DF), {tick(0), tick(60.0)}, {tick(0), tick(59.9)}});
  // docs/model.md: error < 2 deg for 20 s (ticks every 0.5 s: settled at t = 20).
  for (bool sunlit : {true, false}) {
    const ModeInputs e = with(tick(0, sunlit), err(1.9));
    c.push_back({sunlit ? "slew done sunlit" : "slew done eclipse", SLEW, sunlit ? SUN : EARTH,
                 fresh(SLEW), ramp(e, 0.0, 20.0, 0.5), ramp(e, 0.0, 19.5, 0.5)});
  }
  c.push_back({"eclipse entry",
               SUN,
               EARTH,
               fresh(SUN),
               {tick(0, true), tick(1, false)},
               {tick(0, true), tick(1, true)}});
  c.push_back({"eclipse exit",
               EARTH,
               SUN,
               fresh(EARTH),
               {tick(0, false), tick(1, true)},
               {tick(0, false), tick(1, false)}});
  for (bool sunlit : {true, false}) {
    const Mode from = sunlit ? SUN : EARTH;
    c.push_back({"pericenter desaturation",
                 from,
                 DESAT,
                 fresh(from),
                 {tick(0, sunlit), with(tick(1, sunlit), peri(kWJ))},
                 {with(tick(0, sunlit), peri(kJ)), with(tick(1, sunlit), peri(kJ))}});
    c.push_back({"momentum desaturation",
                 from,
                 DESAT,
                 fresh(from),
                 {tick(0, sunlit), with(tick(1, sunlit), frac(0.81, kWJ))},
                 {with(tick(0, sunlit), frac(0.81, kJ)), with(tick(1, sunlit), frac(0.8, kWJ))}});
    // docs/model.md "Actuators": a desaturation ends when the momentum is removed (no jet
    // pulse reduces it), however it was entered, and not before.
    c.push_back({"desaturation done",
                 DESAT,
                 from,
                 fresh(DESAT),
                 {removedAt(0, sunlit, false), removedAt(0.1, sunlit, true)},
                 {removedAt(0, sunlit, false), removedAt(299.9, sunlit, false)}});
    c.push_back({"momentum desaturation done",
                 DESAT,
                 from,
                 momentumDesat(sunlit),
                 {removedAt(1.0, sunlit, false), removedAt(2.0, sunlit, true)},
                 {removedAt(1.0, sunlit, false), removedAt(299.9, sunlit, false)}});
    // The eclipse boundary stops a desaturation (its target would move); see also
    // DesaturationInterruptedByTheEclipseResumes.
    c.push_back({sunlit ? "desaturation interrupted, left eclipse"
                        : "desaturation interrupted, entered eclipse",
                 DESAT,
                 from,
                 fresh(DESAT),
                 {removedAt(0, !sunlit, false), removedAt(1.0, sunlit, false)},
                 {removedAt(0, sunlit, false), removedAt(1.0, sunlit, false)}});
    // ... or after desaturation_max_duration_s (300 s) at most.
    c.push_back({"desaturation at its maximum length",
                 DESAT,
                 from,
                 fresh(DESAT),
                 {removedAt(0, sunlit, false), removedAt(300.0, sunlit, false)},
                 {removedAt(0, sunlit, false), removedAt(299.9, sunlit, false)}});
  }
  // Actuator fault (a jet stuck open, found by the fault detection): SAFE from every mode
  // at once, ahead of every other row.
  auto fault = [](ModeInputs& in) { in.actuator_fault = true; };
  for (Mode from : {DC, DF, SLEW, SUN, EARTH, DESAT}) {
    const bool sunlit = from != EARTH;
    c.push_back({"actuator fault",
                 from,
                 SAFE,
                 fresh(from),
                 {tick(0, sunlit), with(tick(0.1, sunlit), fault)},
                 {tick(0, sunlit), tick(0.1, sunlit)}});
  }
  // Attitude lost for longer than 60 s.
  for (Mode from : {SLEW, SUN, EARTH}) {
    const bool sunlit = from != EARTH;
    c.push_back({"attitude lost",
                 from,
                 SAFE,
                 fresh(from),
                 {lost(tick(0, sunlit)), lost(tick(60.1, sunlit))},
                 {lost(tick(0, sunlit)), lost(tick(60.0, sunlit))}});
  }
  // In DESATURATION: the loss began in SUN_POINTING 58 s before the pericenter crossing and
  // keeps counting across the transition.
  auto lostThenDesat = [P] {
    ModeMachine m(P, SUN, 0.0);
    for (const ModeInputs& in : ramp(lost(tick(0)), 0.0, 57.0, 1.0)) m.update(in);
    m.update(with(lost(tick(58.0)), [](ModeInputs& in) { in.pericenter_crossed = true; }));
    EXPECT_EQ(m.mode(), DESAT);
    return m;
  };
  c.push_back({"attitude lost",
               DESAT,
               SAFE,
               lostThenDesat,
               {lost(tick(59.0)), lost(tick(60.1))},
               {lost(tick(59.0)), lost(tick(60.0))}});
  return c;
}

TEST(ModeTable, EveryRowFiresExactlyWithItsGuard) {
  std::set<int> fired;
  for (const RowCase& c : rowCases()) {
    const std::string what = c.name + " " + modeName(c.from) + " -> " + modeName(c.to);
    {
      ModeMachine m = c.prepare();
      ASSERT_EQ(m.mode(), c.from) << what;
      const auto tr = runTicks(m, c.fire, what);
      ASSERT_TRUE(tr.has_value()) << what << ": guard true but nothing fired";
      EXPECT_EQ(tr->from, c.from) << what;
      EXPECT_EQ(tr->to, c.to) << what;
      EXPECT_EQ(tr->t_s, c.fire.back().t_s) << what;
      EXPECT_EQ(m.mode(), c.to) << what;
      EXPECT_EQ(m.timeInMode(tr->t_s), 0.0) << what;
      const int row = rowOf(*tr);
      ASSERT_GE(row, 0) << what << ": reason matches no row: " << tr->reason;
      fired.insert(row);
    }
    {
      ModeMachine m = c.prepare();
      const auto tr = runTicks(m, c.hold, what);
      EXPECT_FALSE(tr.has_value()) << what << ": fired with its guard false: " << tr->reason;
      EXPECT_EQ(m.mode(), c.from) << what;
    }
  }
  // Every row of the table is exercised (a row added without a case fails here).
  EXPECT_EQ(fired.size(), ModeMachine::table().size());
}

// Independent statement of the automatic rules (brief / docs/model.md), for constant inputs
// held since the machine started: tm = time in mode = time the inputs have been held.
std::optional<Mode> expectedAutomatic(Mode m, const ModeInputs& in, double tm) {
  if (in.actuator_fault && m != SAFE) return SAFE;
  const bool needs_attitude = m == SLEW || m == SUN || m == EARTH || m == DESAT;
  if (needs_attitude && !in.attitude_valid && tm > 60.0) return SAFE;
  const bool below = in.attitude_valid && in.error_angle_rad < 2.0 * kDegToRad;
  const bool desat =
      in.actuators == kWJ && (in.pericenter_crossed || in.wheel_momentum_fraction > 0.8);
  switch (m) {
    case DC:  // each detumbling phase ends once its law's cut-off is reached, not before
      if (tm >= 2500.0 && in.omega_norm_rad_s < kCoarseCutoff) return DF;
      break;
    case DF:
      if (tm >= 60.0 && in.omega_norm_rad_s < kFineCutoff) return SLEW;
      break;
    case SLEW:
      if (below && tm >= 20.0) return in.sunlit ? SUN : EARTH;
      break;
    case SUN:  // the eclipse rule first: a desaturation waits until the re-pointing is over
      if (!in.sunlit) return EARTH;
      if (desat) return DESAT;
      break;
    case EARTH:
      if (in.sunlit) return SUN;
      if (desat) return DESAT;
      break;
    case DESAT:
      if (in.momentum_removed || tm >= 300.0) return in.sunlit ? SUN : EARTH;
      break;
    case SAFE:
      break;
  }
  return std::nullopt;
}

TEST(ModeTable, ExhaustiveOverModesAndRepresentativeInputs) {
  const ModeParams P = params();
  int cases = 0, transitions = 0;
  for (Mode mode : allModes())
    for (double omega : {0.0005, 0.001, 0.1})  // below both cut-offs, between them, above
      for (bool valid : {true, false})
        for (double err_deg : {1.0, 10.0, kNaN})
          for (bool sunlit : {true, false})
            for (bool peri : {true, false})
              for (double frac : {0.1, 0.9})
                for (bool removed : {false, true})
                  for (ActuatorConfig act : {kJ, kWJ})
                    for (bool fault : {false, true})
                      for (double T : {1.0, 25.0, 100.0, 299.0, 3000.0}) {
                        ModeInputs in = tick(0.0, sunlit);
                        in.actuator_fault = fault;
                        in.omega_norm_rad_s = omega;
                        in.attitude_valid = valid;
                        in.error_angle_rad = err_deg * kDegToRad;
                        in.pericenter_crossed = peri;
                        in.wheel_momentum_fraction = frac;
                        in.momentum_removed = removed;
                        in.actuators = act;
                        ModeMachine m(P, mode, 0.0);
                        ++cases;
                        std::optional<Mode> expected = expectedAutomatic(mode, in, 0.0);
                        std::optional<Transition> tr = m.update(in);
                        if (!expected) {
                          ASSERT_FALSE(tr.has_value()) << modeName(mode) << " t=0: " << tr->reason;
                          in.t_s = T;
                          expected = expectedAutomatic(mode, in, T);
                          tr = m.update(in);
                        }
                        const std::string what =
                            std::string(modeName(mode)) + " T=" + std::to_string(T) +
                            " valid=" + std::to_string(valid) + " err=" + std::to_string(err_deg) +
                            " sunlit=" + std::to_string(sunlit) + " peri=" + std::to_string(peri) +
                            " frac=" + std::to_string(frac) +
                            " removed=" + std::to_string(removed) +
                            " wj=" + std::to_string(act == kWJ) + " fault=" + std::to_string(fault);
                        ASSERT_EQ(tr.has_value(), expected.has_value()) << what;
                        if (tr) {
                          ++transitions;
                          EXPECT_EQ(tr->from, mode) << what;
                          EXPECT_EQ(tr->to, *expected) << what;
                          EXPECT_EQ(m.mode(), *expected) << what;
                          EXPECT_GE(rowOf(*tr), 0) << what << ": " << tr->reason;
                        } else {
                          EXPECT_EQ(m.mode(), mode) << what;
                        }
                      }
  EXPECT_EQ(cases, 7 * 3 * 2 * 3 * 2 * 2 * 2 * 2 * 2 * 2 * 5);
  EXPECT_GT(transitions, 0);
}

// ---------------------------------------------------------------------------------------
// Specific behaviours

TEST(ModeTable, SlewSettleTimerResetsWhenErrorRises) {
  ModeMachine m(params(), SLEW, 0.0);
  ModeInputs in = tick(0.0);
  in.error_angle_rad = 1.0 * kDegToRad;
  auto ticks = ramp(in, 0.0, 15.0, 0.5);
  in.error_angle_rad = 3.0 * kDegToRad;  // back above slew_done_deg = 2 at t = 15.5
  ticks = ticks + ramp(in, 15.5, 15.5, 0.5);
  in.error_angle_rad = 1.0 * kDegToRad;
  ticks = ticks + ramp(in, 16.0, 36.0, 0.5);
  // Below again from t = 16: done at 16 + 20 = 36 s, not at 20 s.
  const auto tr = runTicks(m, ticks, "settle reset");
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->t_s, 36.0);
  EXPECT_EQ(tr->to, SUN);
}

TEST(ModeTable, SlewThresholdStrictAndNeedsValidAttitude) {
  {
    // Exactly slew_done_deg is not "below" (docs/model.md: error angle below 2 deg).
    ModeMachine m(params(), SLEW, 0.0);
    ModeInputs in = tick(0.0);
    in.error_angle_rad = 2.0 * kDegToRad;
    EXPECT_FALSE(runTicks(m, ramp(in, 0.0, 40.0, 0.5), "threshold").has_value());
  }
  {
    // A small error reported without a valid attitude does not count.
    ModeMachine m(params(), SLEW, 0.0);
    ModeInputs in = tick(0.0);
    in.attitude_valid = false;
    in.error_angle_rad = 0.5 * kDegToRad;
    EXPECT_FALSE(runTicks(m, ramp(in, 0.0, 40.0, 0.5), "invalid").has_value());
    EXPECT_EQ(m.mode(), SLEW);
  }
}

TEST(ModeTable, EclipseToggling) {
  ModeMachine m(params(), SUN, 0.0);
  // Sunlit 0-1736 s, eclipse to 3944 s, sunlit again (the report's timetable, docs/model.md).
  std::vector<std::pair<double, Mode>> seen;
  for (int k = 0; k <= 60000; ++k) {
    const double t = k * 0.1;
    const bool sunlit = t < 1736.0 || t >= 3944.0;
    if (auto tr = m.update(tick(t, sunlit))) {
      seen.emplace_back(t, tr->to);
      EXPECT_TRUE(startsWith(tr->reason, sunlit ? "left eclipse" : "entered eclipse"));
    }
  }
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_NEAR(seen[0].first, 1736.0, 1e-9);
  EXPECT_EQ(seen[0].second, EARTH);
  EXPECT_NEAR(seen[1].first, 3944.0, 1e-9);
  EXPECT_EQ(seen[1].second, SUN);
}

TEST(ModeTable, DesaturationOnlyWithWheelsAndJets) {
  for (ActuatorConfig act : {kJ, kWJ}) {
    for (bool sunlit : {true, false}) {
      ModeMachine m(params(), sunlit ? SUN : EARTH, 0.0);
      ModeInputs in = tick(0.0, sunlit);
      in.actuators = act;
      in.pericenter_crossed = true;
      in.wheel_momentum_fraction = 0.95;
      const auto tr = m.update(in);
      if (act == kJ) {
        EXPECT_FALSE(tr.has_value()) << "jets only: no wheels to desaturate";
      } else {
        ASSERT_TRUE(tr.has_value());
        EXPECT_EQ(tr->to, DESAT);
        // Pericenter row comes first (its reason names the trigger).
        EXPECT_TRUE(startsWith(tr->reason, "pericenter crossed")) << tr->reason;
      }
    }
  }
}

TEST(ModeTable, DesaturationLastsUntilTheMomentumIsRemovedAtMostTheMaximum) {
  // Entered on high momentum: stays while the momentum is not removed, leaves after 300 s.
  ModeMachine m(params(), EARTH, 0.0);
  ModeInputs in = tick(0.0, false);
  in.wheel_momentum_fraction = 0.81;
  ASSERT_TRUE(m.update(in).has_value());
  ASSERT_EQ(m.mode(), DESAT);
  in.wheel_momentum_fraction = 0.5;
  const auto tr = runTicks(m, ramp(in, 0.5, 300.0, 0.5), "max duration");
  ASSERT_TRUE(tr.has_value());
  EXPECT_NEAR(tr->t_s, 300.0, 1e-9);
  EXPECT_EQ(tr->to, EARTH);
  EXPECT_TRUE(startsWith(tr->reason, "desaturation done")) << tr->reason;
}

TEST(ModeTable, HighMomentumWaitsForThePointingToSettle) {
  // config/control.yaml: desaturation_momentum_settle_s = 200 s of Sun or Earth pointing.
  ModeParams p = params();
  p.desaturation_momentum_settle_s = 200.0;
  ModeMachine m(p, SUN, 0.0);
  ModeInputs in = tick(0.0);
  in.wheel_momentum_fraction = 0.9;
  EXPECT_FALSE(runTicks(m, ramp(in, 0.0, 199.5, 0.5), "settling").has_value());
  in.t_s = 200.0;
  const auto tr = m.update(in);
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->to, DESAT);
  // A pericentre crossing waits the same, and is remembered until then.
  ModeMachine peri(p, SUN, 0.0);
  in = tick(1.0);
  in.pericenter_crossed = true;
  EXPECT_FALSE(peri.update(in).has_value());
  in.pericenter_crossed = false;
  EXPECT_FALSE(runTicks(peri, ramp(in, 1.5, 199.5, 0.5), "pending").has_value());
  in.t_s = 200.0;
  const auto late = peri.update(in);
  ASSERT_TRUE(late.has_value());
  EXPECT_EQ(late->to, DESAT);
  EXPECT_TRUE(startsWith(late->reason, "pericenter crossed")) << late->reason;
  EXPECT_NE(late->reason.find("desaturation pending"), std::string::npos) << late->reason;
  // Done once: back in pointing, no second desaturation without a new crossing.
  in.t_s = 200.5;
  in.momentum_removed = true;
  ASSERT_TRUE(peri.update(in).has_value());
  in.momentum_removed = false;
  EXPECT_FALSE(runTicks(peri, ramp(in, 201.0, 800.0, 0.5), "after").has_value());
}

TEST(ModeTable, DesaturationInterruptedByTheEclipseResumes) {
  ModeParams p = params();
  p.desaturation_momentum_settle_s = 200.0;
  ModeMachine m(p, SUN, 0.0);
  ModeInputs in = tick(500.0, true);
  in.pericenter_crossed = true;
  ASSERT_TRUE(m.update(in).has_value());
  ASSERT_EQ(m.mode(), DESAT);
  in.pericenter_crossed = false;
  in = tick(501.0, false);  // the eclipse begins during the window
  const auto stop = m.update(in);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->to, EARTH);
  EXPECT_TRUE(startsWith(stop->reason, "entered eclipse during the desaturation")) << stop->reason;
  EXPECT_FALSE(runTicks(m, ramp(in, 501.5, 700.5, 0.5), "re-pointing").has_value());
  in.t_s = 701.0;
  const auto again = m.update(in);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->to, DESAT);
}

// Measured over 90 days (adcs_sim --duration 7776000): from day 62 the pericentre falls on
// the tick the eclipse begins. The eclipse rule goes first (Earth pointing), and the
// desaturation waits until that re-pointing has had desaturation_momentum_settle_s.
TEST(ModeTable, PericentreAtTheEclipseEntryWaitsForTheRepointing) {
  ModeParams p = params();
  p.desaturation_momentum_settle_s = 200.0;
  ModeMachine m(p, SUN, 0.0);
  ModeInputs in = tick(1000.0, /*sunlit=*/false);
  in.pericenter_crossed = true;
  const auto first = m.update(in);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->to, EARTH);
  in.pericenter_crossed = false;
  EXPECT_FALSE(runTicks(m, ramp(in, 1000.5, 1199.5, 0.5), "re-pointing").has_value());
  in.t_s = 1200.0;
  const auto desat = m.update(in);
  ASSERT_TRUE(desat.has_value());
  EXPECT_EQ(desat->to, DESAT);
  // Already settled in pointing (300 s in mode): at once.
  ModeMachine s(p, EARTH, 0.0);
  in = tick(300.0, false);
  in.pericenter_crossed = true;
  ASSERT_TRUE(s.update(in).has_value());
  EXPECT_EQ(s.mode(), DESAT);
}

TEST(ModeTable, PericenterDesaturationEndsWhenTheMomentumIsRemoved) {
  ModeMachine m(params(), SUN, 0.0);
  ModeInputs in = tick(0.0);
  in.pericenter_crossed = true;
  in.wheel_momentum_fraction = 0.9;
  ASSERT_TRUE(m.update(in).has_value());
  in.pericenter_crossed = false;
  in.wheel_momentum_fraction = 0.3;
  EXPECT_FALSE(runTicks(m, ramp(in, 0.5, 40.0, 0.5), "dumping").has_value());
  in.t_s = 40.5;
  in.momentum_removed = true;
  const auto tr = m.update(in);
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->to, SUN);
  EXPECT_TRUE(startsWith(tr->reason, "desaturation done (momentum removed")) << tr->reason;
  // Ended at the maximum with the momentum still above 0.8: a momentum desaturation follows.
  ModeMachine again(params(), SUN, 0.0);
  in = tick(0.0);
  in.pericenter_crossed = true;
  ASSERT_TRUE(again.update(in).has_value());
  in.pericenter_crossed = false;
  in.wheel_momentum_fraction = 0.9;
  ASSERT_TRUE(runTicks(again, ramp(in, 0.5, 300.0, 0.5), "max").has_value());
  in.t_s = 300.5;
  const auto next = again.update(in);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->to, DESAT);
  EXPECT_TRUE(startsWith(next->reason, "wheel momentum above")) << next->reason;
}

TEST(ModeTable, AttitudeLossTimerRestartsAfterDetumbling) {
  // No attitude during detumbling (docs/model.md) must not count as a loss when SLEW starts.
  ModeMachine m(params(), DF, 0.0);
  ModeInputs in = lost(tick(0.0));
  auto tr = runTicks(m, ramp(in, 0.0, 60.0, 0.5), "fine");
  ASSERT_TRUE(tr.has_value());
  ASSERT_EQ(tr->to, SLEW);
  // Loss timer starts at the first SLEW update (60.5 s): SAFE once it exceeds 60 s.
  tr = runTicks(m, ramp(in, 60.5, 121.0, 0.5), "slew");
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->t_s, 121.0);
  EXPECT_EQ(tr->to, SAFE);
  EXPECT_TRUE(startsWith(tr->reason, "attitude lost")) << tr->reason;
}

TEST(ModeTable, AttitudeLossTimerResetsWhenAttitudeReturns) {
  ModeMachine m(params(), SUN, 0.0);
  auto ticks = ramp(lost(tick(0.0)), 0.0, 50.0, 1.0) + ramp(tick(0.0), 51.0, 51.0, 1.0) +
               ramp(lost(tick(0.0)), 52.0, 112.0, 1.0);
  // Lost again from 52 s: 112 - 52 = 60 s is not longer than the 60 s timeout.
  EXPECT_FALSE(runTicks(m, ticks, "reset").has_value());
  const auto tr = m.update(lost(tick(113.0)));
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->to, SAFE);
}

TEST(ModeTable, SafeIsLeftOnlyByCommand) {
  ModeMachine m(params(), SAFE, 0.0);
  // Every automatic guard of the other modes true at once, then a long attitude loss.
  double t = 0.0;
  for (bool sunlit : {true, false}) {
    ModeInputs in = tick(t += 1e4, sunlit);
    in.error_angle_rad = 0.0;
    in.pericenter_crossed = true;
    in.wheel_momentum_fraction = 0.99;
    EXPECT_FALSE(m.update(in).has_value());
    in.t_s = t += 1e4;
    EXPECT_FALSE(m.update(lost(in)).has_value());
  }
  EXPECT_EQ(m.mode(), SAFE);
}

TEST(ModeTable, ReasonCarriesTheState) {
  ModeMachine m(params(), DC, 0.0);
  m.update(tick(0.0));
  const auto tr = m.update(tick(2500.0));
  ASSERT_TRUE(tr.has_value());
  EXPECT_NE(tr->reason.find("time in mode 2500.000 s"), std::string::npos) << tr->reason;
}

// ---------------------------------------------------------------------------------------
// Commanded transitions

enum class Allowed { kNo, kAlways, kSlewGuard, kWheelsGuard };

// The allowed commanded transitions, written out from the brief (independent of the table).
Allowed allowedCommand(Mode from, Mode to) {
  if (to == SAFE) return Allowed::kAlways;  // any mode -> SAFE
  if (from == SAFE && (to == DC || to == DF)) return Allowed::kAlways;
  if ((from == SAFE || from == DC || from == DF) && to == SLEW) return Allowed::kSlewGuard;
  if ((from == SUN || from == EARTH) && to == SLEW) return Allowed::kAlways;
  if ((from == SUN && to == EARTH) || (from == EARTH && to == SUN)) return Allowed::kAlways;
  if ((from == SUN || from == EARTH) && to == DESAT) return Allowed::kWheelsGuard;
  return Allowed::kNo;
}

TEST(ModeCommands, AllPairsAcceptedOrRefusedWithReason) {
  // Inputs meeting every guard, and variants failing one guard each.
  ModeInputs good = tick(100.0);
  ModeInputs fast = good;
  fast.omega_norm_rad_s = 0.02;  // > 1 deg/s = 0.01745 rad/s
  ModeInputs no_att = lost(good);
  ModeInputs jets = good;
  jets.actuators = kJ;
  int accepted = 0, refused = 0;
  for (Mode from : allModes()) {
    for (Mode to : allModes()) {
      if (from == to) continue;
      const Allowed a = allowedCommand(from, to);
      for (const ModeInputs* in : {&good, &fast, &no_att, &jets}) {
        bool expect_ok = a != Allowed::kNo;
        if (a == Allowed::kSlewGuard) expect_ok = in != &fast && in != &no_att;
        if (a == Allowed::kWheelsGuard) expect_ok = in != &jets;
        ModeMachine m(params(), from, 0.0);
        const CommandResult r = m.command(to, *in);
        const std::string what = std::string(modeName(from)) + " -> " + modeName(to);
        EXPECT_EQ(r.accepted, expect_ok) << what << ": " << r.reason;
        EXPECT_FALSE(r.reason.empty()) << what;
        if (expect_ok) {
          ++accepted;
          ASSERT_TRUE(r.transition.has_value()) << what;
          EXPECT_EQ(r.transition->from, from);
          EXPECT_EQ(r.transition->to, to);
          EXPECT_EQ(r.transition->t_s, 100.0);
          EXPECT_FALSE(r.transition->reason.empty());
          EXPECT_EQ(m.mode(), to) << what;
          EXPECT_EQ(m.timeInMode(100.0), 0.0) << what;
        } else {
          ++refused;
          EXPECT_FALSE(r.transition.has_value()) << what;
          EXPECT_EQ(m.mode(), from) << what;
          EXPECT_EQ(m.timeInMode(100.0), 100.0) << what;
          EXPECT_NE(r.reason.find(modeName(from)), std::string::npos) << r.reason;
          EXPECT_NE(r.reason.find(modeName(to)), std::string::npos) << r.reason;
          EXPECT_NE(r.reason.find("refused"), std::string::npos) << r.reason;
        }
      }
    }
  }
  // 17 allowed edges (6 to SAFE, 2 SAFE -> detumble, 3 -> SLEW guarded, 2 pointing -> SLEW,
  // 2 pointing swaps, 2 -> DESAT guarded) x 4 inputs, minus 3 x 2 slew-guard and 2 x 1
  // wheels-guard failures.
  EXPECT_EQ(accepted, 17 * 4 - 6 - 2);
  EXPECT_EQ(refused, 42 * 4 - accepted);
  EXPECT_EQ(ModeMachine::commandTable().size(), 17u);
}

TEST(ModeCommands, CommandingCurrentModeIsAcceptedNoOp) {
  for (Mode mode : allModes()) {
    ModeMachine m(params(), mode, 0.0);
    const CommandResult r = m.command(mode, tick(50.0));
    EXPECT_TRUE(r.accepted);
    EXPECT_FALSE(r.transition.has_value());
    EXPECT_FALSE(r.reason.empty());
    EXPECT_EQ(m.mode(), mode);
    EXPECT_EQ(m.timeInMode(50.0), 50.0);  // not re-entered
  }
}

TEST(ModeCommands, SlewRateGuardIsStrict) {
  ModeMachine m(params(), DF, 0.0);
  ModeInputs in = tick(10.0);
  in.omega_norm_rad_s = params().slew_max_rate_rad_s;  // exactly 1 deg/s: not below
  const CommandResult r = m.command(SLEW, in);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("slew_max_rate_deg_s"), std::string::npos) << r.reason;
}

TEST(ModeCommands, AppliedImmediatelyThenAutomaticRulesResume) {
  ModeMachine m(params(), DC, 0.0);
  m.update(tick(0.0));
  ASSERT_TRUE(m.command(SAFE, tick(100.0)).accepted);
  EXPECT_EQ(m.mode(), SAFE);
  EXPECT_FALSE(m.update(tick(3000.0)).has_value());  // SAFE: only by command
  const CommandResult r = m.command(DC, tick(3000.0));
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(m.timeInMode(3000.0), 0.0);
  EXPECT_FALSE(m.update(tick(5499.9)).has_value());
  const auto tr = m.update(tick(5500.0));  // 2500 s after the command
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->to, DF);
}

TEST(ModeCommands, CommandedDesaturationEndsLikeTheOthers) {
  // The same rule as at a pericenter: until the momentum is removed.
  ModeMachine m(params(), EARTH, 0.0);
  ModeInputs in = tick(10.0, false);
  in.wheel_momentum_fraction = 0.5;
  ASSERT_TRUE(m.command(DESAT, in).accepted);
  in.t_s = 60.0;
  EXPECT_FALSE(m.update(in).has_value());
  in.t_s = 60.1;
  in.momentum_removed = true;
  const auto tr = m.update(in);
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->to, EARTH);
}

TEST(ModeCommands, ForcedTargetHoldsUntilSunlitStateChanges) {
  ModeMachine m(params(), SUN, 0.0);
  EXPECT_FALSE(m.update(tick(0.0, true)).has_value());
  ASSERT_TRUE(m.command(EARTH, tick(10.0, true)).accepted);
  EXPECT_TRUE(m.forcedTarget());
  // Sunlit, but the commanded Earth pointing holds.
  EXPECT_FALSE(runTicks(m, ramp(tick(0.0, true), 10.1, 100.0, 0.1), "forced").has_value());
  EXPECT_EQ(m.mode(), EARTH);
  // Eclipse entry: consistent with EARTH, the force is released.
  EXPECT_FALSE(m.update(tick(100.1, false)).has_value());
  EXPECT_FALSE(m.forcedTarget());
  // Leaving the eclipse: the level rule applies again.
  const auto tr = m.update(tick(200.0, true));
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->to, SUN);
  // Forcing SUN in eclipse works the same way.
  m.update(tick(300.0, false));
  ASSERT_EQ(m.mode(), EARTH);
  ASSERT_TRUE(m.command(SUN, tick(301.0, false)).accepted);
  EXPECT_FALSE(m.update(tick(302.0, false)).has_value());
  EXPECT_EQ(m.mode(), SUN);
}

// ---------------------------------------------------------------------------------------
// Resume

TEST(ModeResume, ChoosesAModeConsistentWithTheState) {
  const ModeParams P = params();
  ModeInputs in = tick(0.0);
  in.omega_norm_rad_s = 0.1;  // 5.7 deg/s
  EXPECT_EQ(ModeMachine::resumeMode(P, in), DC);
  in.omega_norm_rad_s = kNaN;  // no rate estimate: start from the beginning
  EXPECT_EQ(ModeMachine::resumeMode(P, in), DC);
  in.omega_norm_rad_s = 0.001;
  EXPECT_EQ(ModeMachine::resumeMode(P, lost(in)), DF);
  in.error_angle_rad = 30.0 * kDegToRad;
  EXPECT_EQ(ModeMachine::resumeMode(P, in), SLEW);
  in.error_angle_rad = 1.0 * kDegToRad;
  EXPECT_EQ(ModeMachine::resumeMode(P, in), SUN);
  in.sunlit = false;
  EXPECT_EQ(ModeMachine::resumeMode(P, in), EARTH);
  in.error_angle_rad = kNaN;
  EXPECT_EQ(ModeMachine::resumeMode(P, in), SLEW);
}

// ---------------------------------------------------------------------------------------
// Full nominal sequence

TEST(ModeSequence, NominalMission) {
  // Scripted environment, ticks of 0.1 s. Orbit of the report (P = 5677 s, sunlit for orbit
  // time 0-1736 s and 3944-5677 s), started 1500 s past pericenter so that the slew ends in
  // sunlight. Pericenter crossings at t = 5677 - 1500 = 4177 s and 9854 s; eclipse entry at
  // 4177 + 1736 = 5913 s, exit at 4177 + 3944 = 8121 s.
  const double P = 5677.0, phase = 1500.0, dt = 0.1;
  ModeMachine m(params(), DC, 0.0);
  double frac = 0.1, slew_start = kNaN;
  std::vector<Transition> log;
  for (int k = 0; k <= 100000; ++k) {
    const double t = k * dt;
    const double tau = std::fmod(t + phase, P);
    ModeInputs in;
    in.t_s = t;
    in.omega_norm_rad_s = 0.2 * std::exp(-t / 400.0);
    in.attitude_valid = m.mode() != DC && m.mode() != DF;
    // Slew error decays from 90 deg with a 30 s time constant; 0.05 deg when pointing.
    in.error_angle_rad = !in.attitude_valid ? kNaN
                         : m.mode() == SLEW ? 90.0 * kDegToRad * std::exp(-(t - slew_start) / 30.0)
                                            : 0.05 * kDegToRad;
    in.sunlit = tau < 1736.0 || tau >= 3944.0;
    in.pericenter_crossed = k > 0 && std::floor((t + phase) / P) > std::floor((t - dt + phase) / P);
    in.wheel_momentum_fraction = frac;
    // Scripted stand-in for "no jet pulse reduces the momentum": below 1 % of h_max.
    in.momentum_removed = frac < 0.01;
    in.actuators = kWJ;
    if (auto tr = m.update(in)) {
      log.push_back(*tr);
      if (tr->to == SLEW) slew_start = t;
    }
    // Wheel momentum grows 2e-4 /s while pointing and decays with tau_d = 5 s while
    // desaturating (docs/model.md "Actuators").
    if (m.mode() == SUN || m.mode() == EARTH) frac += 2e-4 * dt;
    if (m.mode() == DESAT) frac *= std::exp(-dt / 5.0);
  }
  struct Expected {
    Mode from, to;
    double t_s, tol_s;
    const char* reason;
  };
  // Slew: 90 exp(-s/30) < 2 deg after s = 30 ln 45 = 114.2 s, plus 20 s settle -> 2694.2 s.
  // Momentum: 0.1 + 2e-4 (4177 - 2694.2) = 0.3966 at the pericenter, removed (< 0.01) after
  // 5 ln(39.66) = 18.4 s -> 4195.4 s; back to 0.8 at 4195.4 + 0.79 / 2e-4 = 8145.4 s (sunlit
  // again since 8121 s), removed after 5 ln 80 = 21.9 s -> 8167.3 s; at the next pericenter
  // 0.01 + 2e-4 (9854 - 8167.3) = 0.347, removed after 5 ln 34.7 = 17.7 s -> 9871.7 s. The
  // fraction left by a desaturation is anywhere in [0.0098, 0.01) and each end is seen one
  // tick late, so the later times carry up to ~1 s of tick arithmetic.
  const std::vector<Expected> expected = {
      {DC, DF, 2500.0, 1e-6, "coarse detumbling done"},
      {DF, SLEW, 2560.0, 1e-6, "fine detumbling done"},
      {SLEW, SUN, 2694.2, 0.15, "slew done"},
      {SUN, DESAT, 4177.0, 1e-6, "pericenter crossed"},
      {DESAT, SUN, 4195.4, 0.3, "desaturation done"},
      {SUN, EARTH, 5913.0, 1e-6, "entered eclipse"},
      {EARTH, SUN, 8121.0, 1e-6, "left eclipse"},
      {SUN, DESAT, 8145.4, 1.2, "wheel momentum above"},
      {DESAT, SUN, 8167.3, 1.2, "desaturation done"},
      {SUN, DESAT, 9854.0, 1e-6, "pericenter crossed"},
      {DESAT, SUN, 9871.7, 0.3, "desaturation done"},
  };
  ASSERT_EQ(log.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(log[i].from, expected[i].from) << i;
    EXPECT_EQ(log[i].to, expected[i].to) << i;
    EXPECT_NEAR(log[i].t_s, expected[i].t_s, expected[i].tol_s) << i;
    EXPECT_TRUE(startsWith(log[i].reason, expected[i].reason)) << i << ": " << log[i].reason;
  }
}

// ---------------------------------------------------------------------------------------
// docs/modes.dot

TEST(ModeDot, CommittedFileIsCurrent) {
  std::ifstream f(std::string(ADCS_SOURCE_DIR) + "/docs/modes.dot");
  ASSERT_TRUE(f.good()) << "docs/modes.dot missing";
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), ModeMachine::toDot()) << "regenerate docs/modes.dot from toDot()";
}

TEST(ModeDot, OneEdgePerRowAndOneRowPerEdge) {
  using Edge = std::tuple<std::string, std::string, std::string>;
  std::multiset<Edge> solid, dashed;
  std::istringstream dot(ModeMachine::toDot());
  std::string line;
  while (std::getline(dot, line)) {
    const auto arrow = line.find(" -> ");
    if (arrow == std::string::npos || startsWith(line, "//")) continue;
    const std::string from = line.substr(2, arrow - 2);
    const std::string rest = line.substr(arrow + 4);
    const std::string to = rest.substr(0, rest.find(' '));
    const auto q = rest.find("label=\"");
    ASSERT_NE(q, std::string::npos) << line;
    const std::string label = rest.substr(q + 7, rest.rfind('"') - q - 7);
    (rest.find("style=dashed") != std::string::npos ? dashed : solid).insert({from, to, label});
  }
  std::multiset<Edge> rows, commands;
  for (const TransitionRow& r : ModeMachine::table()) {
    rows.insert({modeName(r.from), modeName(r.to), r.label});
  }
  for (const CommandRow& r : ModeMachine::commandTable()) {
    const std::string req = r.requirement;
    commands.insert(
        {modeName(r.from), modeName(r.to), req == "always allowed" ? "cmd" : "cmd: " + req});
  }
  EXPECT_EQ(solid, rows);
  EXPECT_EQ(dashed, commands);
  EXPECT_EQ(solid.size(), ModeMachine::table().size());
}

}  // namespace
}  // namespace adcs
