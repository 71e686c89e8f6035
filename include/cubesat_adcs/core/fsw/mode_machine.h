// Mode machine of the flight software's mode manager (docs/architecture.md "Modes", docs/model.md
// "Control"). ROS-free: time and inputs are passed in, transitions are returned for the
// caller to log and publish.
//
// Automatic transitions are a static table of rows {from, to, guard, reason} evaluated in
// order on every update(); the first row leaving the current mode whose guard is true fires.
// Commanded transitions (the fsw/set_mode service) are a second table; an accepted command
// is applied immediately (the returned Transition is the one to log), so the service
// response already carries the new mode and the next update() starts from it.
//
// Design choices beyond the brief:
// - SLEW, SUN_POINTING, EARTH_POINTING and DESATURATION need an attitude. While in them, the
//   time since attitude_valid last became false is tracked across transitions between them;
//   it restarts when one of them is entered from a mode that needs no attitude (detumbling
//   and SAFE run without one), so the detumbling phase does not count as an attitude loss.
// - The slew settle timer needs attitude_valid and error < slew_done on consecutive updates;
//   any update failing that restarts it.
// - Eclipse rows are level-triggered (SUN_POINTING while in eclipse goes to EARTH_POINTING),
//   except after a commanded SUN <-> EARTH change: that forced target holds until the sunlit
//   state next changes, then the level rule applies again.
// - DESATURATION is entered at a pericenter crossing, on high wheel momentum (fraction >
//   desaturation_momentum_fraction) or by command. Every one lasts until the stored momentum
//   is removed down to the jet pulse quantum (ModeInputs::momentum_removed: no one-tick jet
//   pulse would reduce |A h|), or desaturation_max_duration_s at most, then leaves to
//   SUN_POINTING when sunlit, else EARTH_POINTING. A fraction still above the trigger
//   afterwards re-enters it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/actuator_config.h"
#include "cubesat_adcs/core/common/param_table.h"

namespace adcs {

/// Flight-software modes. The integer values are stable: the ROS mode message uses them.
enum class Mode {
  DETUMBLE_COARSE = 0,
  DETUMBLE_FINE = 1,
  SLEW = 2,
  SUN_POINTING = 3,
  EARTH_POINTING = 4,
  DESATURATION = 5,
  SAFE = 6,
};

/// Number of modes (values 0 .. kModeCount - 1).
constexpr int kModeCount = 7;

/// Upper-case name of a mode, e.g. "SUN_POINTING".
const char* modeName(Mode mode);
/// True in the modes whose law damps the body rate (both detumbling phases and the SAFE rate
/// hold): their jets never add angular momentum (AllocatorInput::damping).
bool dampsRate(Mode mode);
/// True in the modes that point at an attitude target (SLEW, SUN_POINTING, EARTH_POINTING,
/// DESATURATION): they need an attitude estimate and have an error angle; detumbling and SAFE
/// have neither. The one definition the mode machine and the mission statistics use; the
/// registry's mode_sets.pointing, which the Python analysis reads, is the same set
/// (adcs_bag_metrics static_asserts it against names.h names::mode::kPointing: the core may
/// not include the bridge's header).
constexpr bool isPointingMode(Mode mode) {
  return mode == Mode::SLEW || mode == Mode::SUN_POINTING || mode == Mode::EARTH_POINTING ||
         mode == Mode::DESATURATION;
}
/// Inverse of modeName (exact spelling); throws std::invalid_argument on unknown names.
Mode modeFromName(const std::string& name);
/// All modes in integer order.
const std::vector<Mode>& allModes();

/// Attitude target the mode points at (the error angle fed to the machine is to it).
enum class PointingTarget { NONE = 0, SUN = 1, LVLH = 2 };

/// Target of a mode: SUN_POINTING -> SUN, EARTH_POINTING -> LVLH, SLEW and DESATURATION ->
/// SUN when sunlit else LVLH, detumbling and SAFE -> NONE.
PointingTarget pointingTarget(Mode mode, bool sunlit);

/// Thresholds and durations of the transitions (config/control.yaml, "control/modes").
struct ModeParams {
  double detumble_coarse_duration_s = 0.0;  ///< least time in DETUMBLE_COARSE [s]
  double detumble_fine_duration_s = 0.0;    ///< least time in DETUMBLE_FINE [s]
  /// A detumbling phase ends once its law is done, |w| below the law's own cut-off
  /// (control/detumble/coarse_cutoff_rad_s, fine_cutoff_rad_s; the mode manager copies them
  /// from ControlParams), and not before its duration [rad/s]
  double detumble_coarse_done_rad_s = 0.0;
  double detumble_fine_done_rad_s = 0.0;
  double slew_done_rad = 0.0;                   ///< slew done below this error angle [rad]
  double slew_settle_s = 0.0;                   ///< ... held continuously this long [s]
  double slew_max_rate_rad_s = 0.0;             ///< commanded SLEW needs |w| below [rad/s]
  double desaturation_momentum_fraction = 0.0;  ///< desaturate above max|h_i|/h_max
  double desaturation_max_duration_s = 0.0;     ///< a desaturation ends after this at most [s]
  /// A desaturation (pericentre or high momentum) waits until the spacecraft has been this
  /// long in Sun or Earth pointing, so that no re-pointing is under way [s].
  double desaturation_momentum_settle_s = 0.0;
  double attitude_loss_timeout_s = 0.0;  ///< SAFE after attitude lost longer [s]
};

/// Every loaded field's key under control/modes, unit and bounds (the detumble cut-offs come
/// from ControlParams and are not in it).
const ParamTable<ModeParams>& modeParamTable();

/// Load "control/modes/..." (`control` positioned at the top-level key of
/// config/control.yaml); angles in degrees in the file. Throws ConfigError naming the key.
ModeParams loadModeParams(const ParamReader& control);

/// Inputs of one update (one control tick).
struct ModeInputs {
  double t_s = 0.0;                      ///< time of the tick (sim seconds) [s]
  double omega_norm_rad_s = 0.0;         ///< |measured body rate| (gyro) [rad/s]
  bool attitude_valid = false;           ///< the estimator has an attitude solution
  double error_angle_rad = 0.0;          ///< error to pointingTarget(mode); NaN without attitude
  bool sunlit = false;                   ///< spacecraft out of the Earth's shadow
  bool pericenter_crossed = false;       ///< true anomaly crossed 0 since the previous tick
  double wheel_momentum_fraction = 0.0;  ///< max_i |h_i| / h_max
  ActuatorConfig actuators = ActuatorConfig::kJets;  ///< jets or wheels_and_jets
  bool actuator_fault = false;  ///< fault detection found a jet stuck open (SAFE from any mode)
  /// No one-tick jet pulse would reduce the stored wheel momentum |A h| any more and the
  /// wheels' null-space momentum is small (desaturationComplete): a desaturation is done.
  bool momentum_removed = false;
  double stored_momentum_Nms = 0.0;  ///< |A h|, the wheels' momentum in BODY [N m s]
};

/// One mode change, to be logged by the caller.
struct Transition {
  Mode from;
  Mode to;
  double t_s;
  std::string reason;
};
/// "t=<t_s> s  FROM -> TO[ (commanded)]: reason", as the logs and the monitor print it.
std::string describe(const Transition& t, bool commanded);
/// A transition as fsw/mode carries it: automatic, or commanded through fsw/set_mode.
struct ModeChange {
  Transition transition;
  bool commanded = false;
};

/// What a guard sees: the inputs plus the machine's timers at this update.
struct GuardContext {
  const ModeInputs& in;
  const ModeParams& params;
  double time_in_mode_s;      ///< since the current mode was entered [s]
  double slew_settled_s;      ///< error below slew_done continuously for [s] (NaN: not below)
  double attitude_lost_s;     ///< attitude invalid continuously for [s] (NaN: valid/unneeded)
  bool forced_target;         ///< a commanded SUN <-> EARTH choice is holding
  bool desaturation_pending;  ///< a pericentre was crossed in pointing, not yet desaturated
  bool sunlit_changed;        ///< the eclipse state differs from the previous update's
};

/// Guard of a table row.
using Guard = bool (*)(const GuardContext&);

/// One row of the automatic transition table.
struct TransitionRow {
  Mode from;
  Mode to;
  Guard guard;
  const char* label;   ///< short guard text in terms of parameter names (docs/modes.dot)
  const char* reason;  ///< why the transition happens (start of Transition::reason)
};

/// One row of the commanded transition table; guard nullptr means always allowed.
struct CommandRow {
  Mode from;
  Mode to;
  Guard guard;
  const char* requirement;  ///< what the guard requires (refusal reasons quote it)
};

/// Answer to a commanded mode change.
struct CommandResult {
  bool accepted = false;
  std::string reason;                    ///< why accepted or refused, never empty
  std::optional<Transition> transition;  ///< set when the mode actually changed
};

class ModeMachine {
 public:
  /// Throws std::invalid_argument naming the parameter when params are not physical.
  ModeMachine(const ModeParams& params, Mode initial, double t0_s);

  /// Evaluate the table for one tick; returns the transition when one fires. Throws
  /// std::invalid_argument when t_s is not finite or earlier than the previous call.
  std::optional<Transition> update(const ModeInputs& in);

  /// Commanded mode change at in.t_s, checked against commandTable(); applied at once when
  /// accepted. Commanding the current mode is accepted as a no-op (no transition).
  CommandResult command(Mode target, const ModeInputs& in);

  Mode mode() const { return mode_; }
  /// Seconds since the current mode was entered.
  double timeInMode(double t_s) const { return t_s - t_entry_s_; }
  /// True while a commanded SUN <-> EARTH choice overrides the eclipse rule.
  bool forcedTarget() const { return forced_target_; }
  const ModeParams& params() const { return params_; }

  /// The automatic transition table, in evaluation order.
  static const std::vector<TransitionRow>& table();
  /// The allowed commanded transitions (from != to).
  static const std::vector<CommandRow>& commandTable();

  /// Mode for a restarted mode manager, from the current state: |w| >= slew_max_rate ->
  /// DETUMBLE_COARSE; low rates without attitude -> DETUMBLE_FINE (rate damping with the
  /// observer, then SLEW as usual); low rates with attitude -> SUN_POINTING / EARTH_POINTING
  /// as the eclipse state calls for when error_angle_rad (to that target) is below
  /// slew_done, else SLEW. Never DESATURATION or SAFE.
  static Mode resumeMode(const ModeParams& params, const ModeInputs& in);

  /// Graphviz digraph of both tables: one solid edge per automatic row labelled with its
  /// guard, one dashed edge per commanded row. docs/modes.dot is this text.
  static std::string toDot();

 private:
  void enter(Mode to, double t_s);
  GuardContext context(const ModeInputs& in) const;

  ModeParams params_;
  Mode mode_;
  double t_entry_s_;
  double t_last_s_;
  double settle_start_s_;         // NaN while the slew error is not below slew_done
  double attitude_lost_since_s_;  // NaN while the attitude is valid (or not needed)
  std::optional<bool> last_sunlit_;
  bool forced_target_ = false;
  bool desaturation_pending_ = false;  // pericentre crossed in SUN/EARTH pointing, not yet done
  bool sunlit_changed_ = false;        // at this update
};

}  // namespace adcs
