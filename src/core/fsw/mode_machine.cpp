#include "cubesat_adcs/core/fsw/mode_machine.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace adcs {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<Mode> kAllModes = {
    Mode::DETUMBLE_COARSE, Mode::DETUMBLE_FINE, Mode::SLEW, Mode::SUN_POINTING,
    Mode::EARTH_POINTING,  Mode::DESATURATION,  Mode::SAFE};

bool wheelsFitted(const GuardContext& c) {
  return c.in.actuators == ActuatorConfig::kWheelsAndJets;
}

// ---- automatic guards ----
bool actuatorFault(const GuardContext& c) { return c.in.actuator_fault; }
bool attitudeLost(const GuardContext& c) {
  return c.attitude_lost_s > c.params.attitude_loss_timeout_s;
}
// A detumbling phase hands over only what the next one can take: the fine phase's jets
// remove 1 deg/s of roll in about 40 s at best (their pure roll couple is 15 uN m), and the
// slew starts from a spacecraft at rest (docs/results.md "Detumbling that stalls").
bool coarseDone(const GuardContext& c) {
  return c.time_in_mode_s >= c.params.detumble_coarse_duration_s &&
         c.in.omega_norm_rad_s < c.params.detumble_coarse_done_rad_s;
}
bool fineDone(const GuardContext& c) {
  return c.time_in_mode_s >= c.params.detumble_fine_duration_s &&
         c.in.omega_norm_rad_s < c.params.detumble_fine_done_rad_s;
}
bool slewSettled(const GuardContext& c) { return c.slew_settled_s >= c.params.slew_settle_s; }
bool slewSettledSunlit(const GuardContext& c) { return slewSettled(c) && c.in.sunlit; }
bool slewSettledEclipse(const GuardContext& c) { return slewSettled(c) && !c.in.sunlit; }
// After a pericentre crossing (remembered until done), and on high momentum, once the
// pointing has settled: the slew or a SUN <-> EARTH re-pointing would otherwise still be
// under way during the desaturation (measured over 90 days: from day 62 on the pericentre
// falls on the eclipse entry, and a desaturation started there re-points by 95 deg).
bool pericenterDesaturation(const GuardContext& c) {
  return c.desaturation_pending && c.time_in_mode_s >= c.params.desaturation_momentum_settle_s &&
         wheelsFitted(c);
}
bool momentumDesaturation(const GuardContext& c) {
  return c.in.wheel_momentum_fraction > c.params.desaturation_momentum_fraction &&
         c.time_in_mode_s >= c.params.desaturation_momentum_settle_s && wheelsFitted(c);
}
bool inEclipseUnforced(const GuardContext& c) { return !c.in.sunlit && !c.forced_target; }
bool sunlitUnforced(const GuardContext& c) { return c.in.sunlit && !c.forced_target; }
// Every desaturation (pericentre, high momentum, commanded) lasts until the jets cannot
// reduce the stored momentum any further (ModeInputs::momentum_removed), or at most
// desaturation_max_duration_s.
bool desaturationDone(const GuardContext& c) {
  return c.in.momentum_removed || c.time_in_mode_s >= c.params.desaturation_max_duration_s;
}
bool desaturationDoneSunlit(const GuardContext& c) { return desaturationDone(c) && c.in.sunlit; }
// The eclipse boundary during a desaturation moves its target (Sun <-> Earth): the window
// stops, the re-pointing goes first, and the desaturation resumes once it has settled
// (measured over 90 days: windows that crossed the eclipse entry re-pointed by up to 110 deg
// with the jets firing).
bool desaturationInterruptedSunlit(const GuardContext& c) {
  return c.sunlit_changed && c.in.sunlit;
}
bool desaturationInterruptedEclipse(const GuardContext& c) {
  return c.sunlit_changed && !c.in.sunlit;
}
bool desaturationDoneEclipse(const GuardContext& c) { return desaturationDone(c) && !c.in.sunlit; }

// ---- command guards ----
bool slewCommandAllowed(const GuardContext& c) {
  return c.in.omega_norm_rad_s < c.params.slew_max_rate_rad_s && c.in.attitude_valid;
}

constexpr const char* kFaultLabel = "actuator fault detected";
constexpr const char* kFaultReason =
    "actuator fault: momentum residual above the stuck-jet threshold for persistence_s "
    "(a jet stuck open or closed)";
constexpr const char* kLostLabel = "attitude invalid > attitude_loss_timeout_s";
constexpr const char* kLostReason = "attitude lost for longer than attitude_loss_timeout_s";

const std::vector<TransitionRow> kTable = {
    {Mode::DETUMBLE_COARSE, Mode::SAFE, actuatorFault, kFaultLabel, kFaultReason},
    {Mode::DETUMBLE_FINE, Mode::SAFE, actuatorFault, kFaultLabel, kFaultReason},
    {Mode::SLEW, Mode::SAFE, actuatorFault, kFaultLabel, kFaultReason},
    {Mode::SUN_POINTING, Mode::SAFE, actuatorFault, kFaultLabel, kFaultReason},
    {Mode::EARTH_POINTING, Mode::SAFE, actuatorFault, kFaultLabel, kFaultReason},
    {Mode::DESATURATION, Mode::SAFE, actuatorFault, kFaultLabel, kFaultReason},
    {Mode::SLEW, Mode::SAFE, attitudeLost, kLostLabel, kLostReason},
    {Mode::SUN_POINTING, Mode::SAFE, attitudeLost, kLostLabel, kLostReason},
    {Mode::EARTH_POINTING, Mode::SAFE, attitudeLost, kLostLabel, kLostReason},
    {Mode::DESATURATION, Mode::SAFE, attitudeLost, kLostLabel, kLostReason},
    {Mode::DETUMBLE_COARSE, Mode::DETUMBLE_FINE, coarseDone,
     "time in mode >= detumble_coarse_duration_s, |w| < coarse_cutoff",
     "coarse detumbling done (time in mode >= detumble_coarse_duration_s, |w| below the "
     "coarse law's cut-off)"},
    {Mode::DETUMBLE_FINE, Mode::SLEW, fineDone,
     "time in mode >= detumble_fine_duration_s, |w| < fine_cutoff",
     "fine detumbling done (time in mode >= detumble_fine_duration_s, |w| below the fine "
     "law's cut-off)"},
    {Mode::SLEW, Mode::SUN_POINTING, slewSettledSunlit,
     "error < slew_done_deg for slew_settle_s, sunlit",
     "slew done (error below slew_done_deg for slew_settle_s), sunlit: Sun pointing"},
    {Mode::SLEW, Mode::EARTH_POINTING, slewSettledEclipse,
     "error < slew_done_deg for slew_settle_s, eclipse",
     "slew done (error below slew_done_deg for slew_settle_s), in eclipse: Earth pointing"},
    {Mode::SUN_POINTING, Mode::EARTH_POINTING, inEclipseUnforced, "eclipse (target not forced)",
     "entered eclipse: Earth pointing"},
    {Mode::EARTH_POINTING, Mode::SUN_POINTING, sunlitUnforced, "sunlit (target not forced)",
     "left eclipse: Sun pointing"},
    {Mode::SUN_POINTING, Mode::DESATURATION, pericenterDesaturation,
     "pericenter crossed (remembered), time in mode >= desaturation_momentum_settle_s, "
     "wheels_and_jets",
     "pericenter crossed: periodic wheel desaturation"},
    {Mode::SUN_POINTING, Mode::DESATURATION, momentumDesaturation,
     "max|h|/h_max > desaturation_momentum_fraction, time in mode >= "
     "desaturation_momentum_settle_s, wheels_and_jets",
     "wheel momentum above desaturation_momentum_fraction"},
    {Mode::EARTH_POINTING, Mode::DESATURATION, pericenterDesaturation,
     "pericenter crossed (remembered), time in mode >= desaturation_momentum_settle_s, "
     "wheels_and_jets",
     "pericenter crossed: periodic wheel desaturation"},
    {Mode::EARTH_POINTING, Mode::DESATURATION, momentumDesaturation,
     "max|h|/h_max > desaturation_momentum_fraction, time in mode >= "
     "desaturation_momentum_settle_s, wheels_and_jets",
     "wheel momentum above desaturation_momentum_fraction"},
    {Mode::DESATURATION, Mode::SUN_POINTING, desaturationDoneSunlit,
     "momentum removed (no jet pulse reduces |A h|) or time in mode >= "
     "desaturation_max_duration_s, sunlit",
     "desaturation done (momentum removed down to the jet pulse quantum, or "
     "desaturation_max_duration_s elapsed), sunlit: Sun pointing"},
    {Mode::DESATURATION, Mode::EARTH_POINTING, desaturationDoneEclipse,
     "momentum removed (no jet pulse reduces |A h|) or time in mode >= "
     "desaturation_max_duration_s, eclipse",
     "desaturation done (momentum removed down to the jet pulse quantum, or "
     "desaturation_max_duration_s elapsed), in eclipse: Earth pointing"},
    {Mode::DESATURATION, Mode::SUN_POINTING, desaturationInterruptedSunlit,
     "left eclipse (desaturation pending)",
     "left eclipse during the desaturation: Sun pointing first, the desaturation resumes "
     "after the re-pointing"},
    {Mode::DESATURATION, Mode::EARTH_POINTING, desaturationInterruptedEclipse,
     "entered eclipse (desaturation pending)",
     "entered eclipse during the desaturation: Earth pointing first, the desaturation resumes "
     "after the re-pointing"},
};

constexpr const char* kAlways = "always allowed";
constexpr const char* kSlewNeeds = "|w| < slew_max_rate_deg_s and a valid attitude";
constexpr const char* kForced = "always allowed; forces the target until the sunlit state changes";
constexpr const char* kWheelsOnly = "actuators wheels_and_jets";

const std::vector<CommandRow> kCommandTable = {
    {Mode::DETUMBLE_COARSE, Mode::SAFE, nullptr, kAlways},
    {Mode::DETUMBLE_FINE, Mode::SAFE, nullptr, kAlways},
    {Mode::SLEW, Mode::SAFE, nullptr, kAlways},
    {Mode::SUN_POINTING, Mode::SAFE, nullptr, kAlways},
    {Mode::EARTH_POINTING, Mode::SAFE, nullptr, kAlways},
    {Mode::DESATURATION, Mode::SAFE, nullptr, kAlways},
    {Mode::SAFE, Mode::DETUMBLE_COARSE, nullptr, kAlways},
    {Mode::SAFE, Mode::DETUMBLE_FINE, nullptr, kAlways},
    {Mode::SAFE, Mode::SLEW, slewCommandAllowed, kSlewNeeds},
    {Mode::DETUMBLE_COARSE, Mode::SLEW, slewCommandAllowed, kSlewNeeds},
    {Mode::DETUMBLE_FINE, Mode::SLEW, slewCommandAllowed, kSlewNeeds},
    {Mode::SUN_POINTING, Mode::SLEW, nullptr, kAlways},
    {Mode::EARTH_POINTING, Mode::SLEW, nullptr, kAlways},
    {Mode::SUN_POINTING, Mode::EARTH_POINTING, nullptr, kForced},
    {Mode::EARTH_POINTING, Mode::SUN_POINTING, nullptr, kForced},
    {Mode::SUN_POINTING, Mode::DESATURATION, wheelsFitted, kWheelsOnly},
    {Mode::EARTH_POINTING, Mode::DESATURATION, wheelsFitted, kWheelsOnly},
};

bool isPointing(Mode m) { return m == Mode::SUN_POINTING || m == Mode::EARTH_POINTING; }

// One-line snapshot of the state a guard looked at, appended to reasons.
std::string describe(const GuardContext& c) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << "time in mode " << c.time_in_mode_s << " s, |w| "
     << c.in.omega_norm_rad_s * kRadToDeg << " deg/s, attitude "
     << (c.in.attitude_valid ? "valid" : "invalid") << ", error "
     << c.in.error_angle_rad * kRadToDeg << " deg, " << (c.in.sunlit ? "sunlit" : "eclipse")
     << ", pericenter " << (c.in.pericenter_crossed ? "crossed" : "not crossed")
     << (c.desaturation_pending ? " (desaturation pending)" : "") << ", wheel momentum fraction "
     << c.in.wheel_momentum_fraction << ", stored momentum " << std::setprecision(6)
     << c.in.stored_momentum_Nms << " N m s"
     << (c.in.momentum_removed ? " (at the pulse quantum)" : "") << ", actuators "
     << toString(c.in.actuators);
  return os.str();
}

void validate(const ModeParams& p) { validateFields(modeParamTable(), p); }

void requireTime(double t_s, double t_last_s, const char* where) {
  if (!std::isfinite(t_s)) {
    throw std::invalid_argument(std::string(where) + ": t_s must be finite");
  }
  if (t_s < t_last_s) {
    std::ostringstream os;
    os << where << ": t_s = " << t_s << " s is earlier than the previous call (" << t_last_s
       << " s)";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

bool dampsRate(Mode mode) { return mode == Mode::DETUMBLE_COARSE; }

const char* modeName(Mode mode) {
  switch (mode) {
    case Mode::DETUMBLE_COARSE:
      return "DETUMBLE_COARSE";
    case Mode::DETUMBLE_FINE:
      return "DETUMBLE_FINE";
    case Mode::SLEW:
      return "SLEW";
    case Mode::SUN_POINTING:
      return "SUN_POINTING";
    case Mode::EARTH_POINTING:
      return "EARTH_POINTING";
    case Mode::DESATURATION:
      return "DESATURATION";
    case Mode::SAFE:
      return "SAFE";
  }
  throw std::invalid_argument("modeName: invalid Mode value " +
                              std::to_string(static_cast<int>(mode)));
}

Mode modeFromName(const std::string& name) {
  for (Mode m : kAllModes) {
    if (name == modeName(m)) return m;
  }
  std::string known;
  for (Mode m : kAllModes) known += std::string(known.empty() ? "" : ", ") + modeName(m);
  throw std::invalid_argument("unknown mode '" + name + "' (known: " + known + ")");
}

const std::vector<Mode>& allModes() { return kAllModes; }

PointingTarget pointingTarget(Mode mode, bool sunlit) {
  switch (mode) {
    case Mode::SUN_POINTING:
      return PointingTarget::SUN;
    case Mode::EARTH_POINTING:
      return PointingTarget::LVLH;
    case Mode::SLEW:
    case Mode::DESATURATION:
      return sunlit ? PointingTarget::SUN : PointingTarget::LVLH;
    case Mode::SAFE:  // power-safe: the panel normal to the Sun, in eclipse too (no re-pointing)
      return PointingTarget::SUN;
    case Mode::DETUMBLE_COARSE:
    case Mode::DETUMBLE_FINE:
      return PointingTarget::NONE;
  }
  throw std::invalid_argument("pointingTarget: invalid Mode value " +
                              std::to_string(static_cast<int>(mode)));
}

const ParamTable<ModeParams>& modeParamTable() {
  using P = ModeParams;
  static const ParamTable<P> table{
      "ModeParams",
      {{"detumble_coarse_duration_s", "detumble_coarse_duration_s", &P::detumble_coarse_duration_s,
        units::si("s"), Bounds::nonNegative(), "least time in DETUMBLE_COARSE"},
       {"detumble_fine_duration_s", "detumble_fine_duration_s", &P::detumble_fine_duration_s,
        units::si("s"), Bounds::nonNegative(), "least time in DETUMBLE_FINE"},
       {"slew_done_deg", "slew_done_rad", &P::slew_done_rad, units::deg(),
        Bounds::openClosed(0.0, 180.0), "slew done below this error angle"},
       {"slew_settle_s", "slew_settle_s", &P::slew_settle_s, units::si("s"), Bounds::nonNegative(),
        "... held continuously this long"},
       {"slew_max_rate_deg_s", "slew_max_rate_rad_s", &P::slew_max_rate_rad_s, units::degPerS(),
        Bounds::positive(), "commanded SLEW needs |w| below"},
       {"desaturation_momentum_fraction", "desaturation_momentum_fraction",
        &P::desaturation_momentum_fraction, units::si("-"), Bounds::openClosed(0.0, 1.0),
        "desaturate above max|h_i| / h_max"},
       {"desaturation_max_duration_s", "desaturation_max_duration_s",
        &P::desaturation_max_duration_s, units::si("s"), Bounds::positive(),
        "a desaturation ends after this at most"},
       {"desaturation_momentum_settle_s", "desaturation_momentum_settle_s",
        &P::desaturation_momentum_settle_s, units::si("s"), Bounds::nonNegative(),
        "time in Sun or Earth pointing before a desaturation"},
       {"attitude_loss_timeout_s", "attitude_loss_timeout_s", &P::attitude_loss_timeout_s,
        units::si("s"), Bounds::nonNegative(), "SAFE after attitude lost longer"}}};
  return table;
}

ModeParams loadModeParams(const ParamReader& control) {
  ModeParams p;
  loadFields(control.sub("modes"), modeParamTable(), p);
  return p;
}

ModeMachine::ModeMachine(const ModeParams& params, Mode initial, double t0_s)
    : params_(params),
      mode_(initial),
      t_entry_s_(t0_s),
      t_last_s_(t0_s),
      settle_start_s_(kNaN),
      attitude_lost_since_s_(kNaN) {
  validate(params_);
  const int m = static_cast<int>(initial);
  if (m < 0 || m >= kModeCount) {
    throw std::invalid_argument("ModeMachine: initial mode value " + std::to_string(m) +
                                " is not a Mode");
  }
  if (!std::isfinite(t0_s)) throw std::invalid_argument("ModeMachine: t0_s must be finite");
}

const std::vector<TransitionRow>& ModeMachine::table() { return kTable; }

const std::vector<CommandRow>& ModeMachine::commandTable() { return kCommandTable; }

void ModeMachine::enter(Mode to, double t_s) {
  mode_ = to;
  if (to != Mode::SUN_POINTING && to != Mode::EARTH_POINTING) desaturation_pending_ = false;
  t_entry_s_ = t_s;
  settle_start_s_ = kNaN;
  if (!isPointingMode(to)) attitude_lost_since_s_ = kNaN;
}

GuardContext ModeMachine::context(const ModeInputs& in) const {
  return GuardContext{in,
                      params_,
                      in.t_s - t_entry_s_,
                      in.t_s - settle_start_s_,
                      in.t_s - attitude_lost_since_s_,
                      forced_target_,
                      desaturation_pending_,
                      sunlit_changed_};
}

std::optional<Transition> ModeMachine::update(const ModeInputs& in) {
  requireTime(in.t_s, t_last_s_, "ModeMachine::update");
  t_last_s_ = in.t_s;

  sunlit_changed_ = last_sunlit_.has_value() && *last_sunlit_ != in.sunlit;
  if (sunlit_changed_) forced_target_ = false;
  last_sunlit_ = in.sunlit;

  if (isPointingMode(mode_) && !in.attitude_valid) {
    if (std::isnan(attitude_lost_since_s_)) attitude_lost_since_s_ = in.t_s;
  } else {
    attitude_lost_since_s_ = kNaN;
  }

  const bool below = in.attitude_valid && in.error_angle_rad < params_.slew_done_rad;
  if (mode_ == Mode::SLEW && below) {
    if (std::isnan(settle_start_s_)) settle_start_s_ = in.t_s;
  } else {
    settle_start_s_ = kNaN;
  }

  if (in.pericenter_crossed && (mode_ == Mode::SUN_POINTING || mode_ == Mode::EARTH_POINTING)) {
    desaturation_pending_ = true;
  }

  const GuardContext ctx = context(in);
  for (const TransitionRow& row : kTable) {
    if (row.from != mode_ || !row.guard(ctx)) continue;
    Transition tr{mode_, row.to, in.t_s, std::string(row.reason) + " [" + describe(ctx) + "]"};
    enter(row.to, in.t_s);
    forced_target_ = false;
    if (row.guard == desaturationInterruptedSunlit || row.guard == desaturationInterruptedEclipse) {
      desaturation_pending_ = true;
    }
    return tr;
  }
  return std::nullopt;
}

CommandResult ModeMachine::command(Mode target, const ModeInputs& in) {
  requireTime(in.t_s, t_last_s_, "ModeMachine::command");
  const int target_value = static_cast<int>(target);
  if (target_value < 0 || target_value >= kModeCount) {
    return {false, "command refused: mode value " + std::to_string(target_value) + " is not a Mode",
            std::nullopt};
  }
  t_last_s_ = in.t_s;
  const std::string edge = std::string(modeName(mode_)) + " -> " + modeName(target);
  if (target == mode_) {
    return {true, std::string("already in ") + modeName(mode_) + ": no-op", std::nullopt};
  }

  const CommandRow* row = nullptr;
  std::string allowed;
  for (const CommandRow& r : kCommandTable) {
    if (r.from != mode_) continue;
    allowed += std::string(allowed.empty() ? "" : ", ") + modeName(r.to);
    if (r.to == target) row = &r;
  }
  const GuardContext ctx = context(in);
  if (row == nullptr) {
    return {false,
            "command " + edge + " refused: not an allowed commanded transition (allowed from " +
                modeName(mode_) + ": " + allowed + ")",
            std::nullopt};
  }
  if (row->guard != nullptr && !row->guard(ctx)) {
    return {
        false,
        "command " + edge + " refused: requires " + row->requirement + " [" + describe(ctx) + "]",
        std::nullopt};
  }

  const std::string reason = "command " + edge + " accepted (" + row->requirement + ")";
  Transition tr{mode_, target, in.t_s, reason + " [" + describe(ctx) + "]"};
  const bool forced = isPointing(mode_) && isPointing(target);
  enter(target, in.t_s);
  forced_target_ = forced;
  last_sunlit_ = in.sunlit;
  return {true, reason, tr};
}

Mode ModeMachine::resumeMode(const ModeParams& params, const ModeInputs& in) {
  if (!(in.omega_norm_rad_s < params.slew_max_rate_rad_s)) return Mode::DETUMBLE_COARSE;
  if (!in.attitude_valid) return Mode::DETUMBLE_FINE;
  if (!(in.error_angle_rad < params.slew_done_rad)) return Mode::SLEW;
  return in.sunlit ? Mode::SUN_POINTING : Mode::EARTH_POINTING;
}

std::string ModeMachine::toDot() {
  std::ostringstream os;
  os << "// Generated by adcs::ModeMachine::toDot(); test_mode_machine checks it is current.\n"
     << "// Solid: automatic transitions (one per table row, in evaluation order, labelled\n"
     << "// with the guard). Dashed: transitions allowed by command (fsw/set_mode).\n"
     << "digraph modes {\n"
     << "  rankdir=LR;\n"
     << "  node [shape=box, style=rounded];\n";
  for (Mode m : kAllModes) {
    os << "  " << modeName(m) << " [label=\"" << modeName(m) << " (" << static_cast<int>(m)
       << ")\"];\n";
  }
  for (const TransitionRow& r : kTable) {
    os << "  " << modeName(r.from) << " -> " << modeName(r.to) << " [label=\"" << r.label
       << "\"];\n";
  }
  for (const CommandRow& r : kCommandTable) {
    os << "  " << modeName(r.from) << " -> " << modeName(r.to) << " [style=dashed, label=\"cmd";
    if (std::string(r.requirement) != kAlways) os << ": " << r.requirement;
    os << "\"];\n";
  }
  os << "}\n";
  return os.str();
}

std::string describe(const Transition& t, bool commanded) {
  char time[32];
  std::snprintf(time, sizeof(time), "t=%8.1f s", t.t_s);
  return std::string(time) + "  " + modeName(t.from) + " -> " + modeName(t.to) +
         (commanded ? " (commanded)" : "") + ": " + t.reason;
}

}  // namespace adcs
