// Streaming mission statistics: the numbers of the report (detumble time, rate after the
// fine phase, error angle per mode, propellant per orbit, peak wheel momentum) and what it
// lacks (star-tracker availability, estimation error), in memory that does not grow with
// the run (quantiles from a fine logarithmic histogram).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cubesat_adcs/core/fsw/mode_machine.h"
#include "cubesat_adcs/core/mission/simulation.h"

namespace adcs {

/// Mean, max and quantiles of a positive quantity, streaming. Values are binned on a log
/// grid of `bins` between lo and hi (relative resolution (hi/lo)^(1/bins)); values below
/// lo count in the first bin, above hi in the last. Exact mean and max.
class StreamingStats {
 public:
  StreamingStats(double lo = 1e-9, double hi = 200.0, int bins = 4000);
  void add(double x);
  long count() const { return count_; }
  double mean() const { return count_ ? sum_ / count_ : 0.0; }
  double max() const { return max_; }
  /// q in [0, 1]; the upper edge of the bin holding the q-th value (0 when empty).
  double quantile(double q) const;

 private:
  double log_lo_, log_hi_;
  std::vector<long> counts_;
  long count_ = 0;
  double sum_ = 0.0;
  double max_ = 0.0;
};

struct MissionSummary {
  double duration_s = 0.0;
  double orbit_period_s = 0.0;
  double control_period_s = 0.0;
  double detumble_time_to_1deg_s = -1.0;  ///< first t with true |w| < 1 deg/s (-1: never)
  double rate_after_fine_deg_s = -1.0;    ///< true |w| when DETUMBLE_FINE ends (-1: never)
  std::array<long, kModeCount> mode_ticks{};
  std::array<double, kModeCount> error_mean_deg{}, error_p95_deg{}, error_max_deg{};
  double pointing_error_mean_deg = 0.0, pointing_error_p95_deg = 0.0, pointing_error_max_deg = 0.0;
  double propellant_total_kg = 0.0;
  double propellant_detumble_kg = 0.0;
  double propellant_pointing_kg = 0.0;
  double pointing_duration_s = 0.0;        ///< time after the first SLEW entry
  double propellant_per_orbit_kg = 0.0;    ///< pointing propellant per orbit period
  double peak_wheel_momentum_Nms = 0.0;    ///< max_i |h_i| over the run
  double star_tracker_availability = 0.0;  ///< valid samples / samples, after detumbling
  double estimation_error_mean_deg = 0.0, estimation_error_p95_deg = 0.0,
         estimation_error_max_deg = 0.0;  ///< estimate vs truth, pointing phase
  long desaturations = 0;
  long transitions = 0;
  /// Error angle per mode in steady state: ticks more than steady_after_s after the last
  /// mode change (the switch transients dominate the means otherwise).
  double steady_after_s = 400.0;
  std::array<double, kModeCount> steady_error_mean_deg{}, steady_error_p95_deg{},
      steady_error_max_deg{};
  std::array<long, kModeCount> steady_ticks{};
  /// One entry per simulated day (86400 s; the last one may be partial).
  struct Day {
    double peak_wheel_momentum_Nms = 0.0;  ///< max_i |h_i| over the day
    double H_N_mean_Nms = 0.0;             ///< mean |H_N| (body + wheels, ECI) over the day
    double H_N_max_Nms = 0.0;
    double propellant_used_kg = 0.0;  ///< at the end of the day (cumulative)
  };
  std::vector<Day> days;
  double peak_wheel_momentum_after_first_day_Nms = 0.0;  ///< 0 for runs of a day or less
  double H_N_start_Nms = 0.0, H_N_end_Nms = 0.0;         ///< |H_N| at the first and last tick
  /// SAFE: how often the mode machine entered it, and when first (-1: never).
  long safe_entries = 0;
  double first_safe_entry_s = -1.0;
  /// The mode at the last tick, and the reason of the transition into it ("" when the
  /// records carry no reasons, as the graph monitor's do, or the run never left its first).
  std::string final_mode;
  std::string final_mode_reason;
  /// Faults the flight software declared (FaultStage's verdicts), in order.
  struct Declaration {
    double t_s = 0.0;
    std::string kind;  ///< toString(FaultDeclaration::Kind)
    int unit = 0;
  };
  std::vector<Declaration> fault_declarations;
  /// With an injected fault (MissionStatistics::setFaultStart; -1 otherwise): its start, the
  /// first tick from it on with the attitude propagated on the gyro alone (-1: none), the
  /// time from the start until the pointing error last was at or above 1 deg (0: never; the
  /// first steady_after_s of the mission's own re-pointings between pointed modes do not
  /// count, SAFE's do), and the propellant spent from the start on.
  double fault_start_s = -1.0;
  double gyro_propagation_after_fault_s = -1.0;
  double pointing_restored_after_fault_s = -1.0;
  double propellant_after_fault_kg = 0.0;
  /// The configured per-wheel momentum limit |h_i| (MissionStatistics::setWheelLimit; 0:
  /// not given), which formatSummary prints next to the peak.
  double wheel_max_momentum_Nms = 0.0;
};

class MissionStatistics {
 public:
  /// star_tracker_ticks_per_sample: the tracker samples every n-th tick (1 at the default
  /// rates); its availability counts those ticks only.
  MissionStatistics(double orbit_period_s, double control_period_s,
                    long star_tracker_ticks_per_sample = 1);
  void add(const TickRecord& r);
  MissionSummary summary() const;
  /// The start of the first injected fault [s] (the fault statistics of MissionSummary).
  void setFaultStart(double t_s);
  /// The configured per-wheel momentum limit [N m s] (MissionSummary::wheel_max_momentum_Nms).
  void setWheelLimit(double max_momentum_Nms);

 private:
  // The parts of add, in the order it calls them (each reads what the ones before set).
  void addMomentum(const TickRecord& r);  ///< daily momentum and propellant, |H_N|
  void addModes(const TickRecord& r, Mode mode, std::optional<Mode> from);  ///< modes, faults
  void addAfterFault(const TickRecord& r, Mode mode);  ///< recovery after the first fault
  void addPointing(const TickRecord& r, Mode mode);    ///< errors, star-tracker availability

  double orbit_period_s_, dt_;
  MissionSummary s_;
  std::array<StreamingStats, kModeCount> error_by_mode_;
  StreamingStats pointing_error_, estimation_error_;
  std::array<StreamingStats, kModeCount> steady_error_by_mode_;
  double last_transition_s_ = 0.0;
  std::optional<Mode> last_mode_;  ///< of the previous record
  double day_H_sum_ = 0.0;
  long day_ticks_ = 0;
  double propellant_at_slew_kg_ = -1.0;
  double propellant_at_fault_kg_ = -1.0;
  double last_bad_after_fault_s_ = -1.0;   ///< last tick >= 1 deg from the fault on
  double last_nominal_switch_s_ = -1e300;  ///< last change between pointed modes
  double slew_start_s_ = -1.0;
  long st_ticks_per_sample_ = 1, st_samples_ = 0, st_valid_ = 0;
};

/// The statistics of a mission run with `plant`: its orbit period, control period and star
/// tracker rate, the start of its first injected fault (setFaultStart) and its wheel limit
/// (setWheelLimit). adcs_sim, the graph's monitor and adcs_bag_metrics all start from it.
MissionStatistics missionStatistics(const PlantConfig& plant);

/// The numbers the report gives (docs/model.md "Results the report gives"), which
/// formatSummary prints next to ours. The wheel limit is not here: it is the configured one.
struct ReportReference {
  const char* detumble_time;         ///< |w| < 1 deg/s within the 2500 s of phase 1
  const char* rate_after_fine;       ///< about 5e-4 rad/s after the 60 s fine phase
  const char* propellant_per_orbit;  ///< per orbit while pointing, each actuator configuration
};
inline constexpr ReportReference kReportReference = {"< 2500 s", "~0.03 deg/s",
                                                     "12.9 g jets only, 0.035 g wheels"};

/// Human-readable summary table (kReportReference next to ours where the report has a number,
/// the configured wheel limit next to the peak wheel momentum).
std::string formatSummary(const MissionSummary& s, const std::string& title);

/// What the graph's monitor adds to the summary: the ticks it saw of the run's and the speed
/// (sim_s simulated in wall_s).
std::string formatGraphFooter(long seen, long ticks, double sim_s, double wall_s);

/// One progress line of a running mission: sim time of t_end_s, mode, the error angle to
/// the target or (without one, e.g. detumbling) the body rate, and the speed.
std::string formatProgress(const std::string& title, double t_s, double t_end_s, Mode mode,
                           double error_rad, double omega_rad_s, double sim_per_wall);

}  // namespace adcs
