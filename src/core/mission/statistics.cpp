#include "cubesat_adcs/core/mission/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace adcs {

StreamingStats::StreamingStats(double lo, double hi, int bins)
    : log_lo_(std::log(lo)), log_hi_(std::log(hi)), counts_(static_cast<std::size_t>(bins), 0) {}

void StreamingStats::add(double x) {
  if (!std::isfinite(x)) return;
  ++count_;
  sum_ += x;
  max_ = std::max(max_, x);
  const double u = (std::log(std::max(x, 1e-300)) - log_lo_) / (log_hi_ - log_lo_);
  const long n = static_cast<long>(counts_.size());
  const long i = std::clamp(static_cast<long>(std::floor(u * n)), 0L, n - 1);
  ++counts_[static_cast<std::size_t>(i)];
}

double StreamingStats::quantile(double q) const {
  if (count_ == 0) return 0.0;
  const long target = std::max(1L, static_cast<long>(std::ceil(q * count_)));
  long seen = 0;
  const long n = static_cast<long>(counts_.size());
  for (long i = 0; i < n; ++i) {
    seen += counts_[static_cast<std::size_t>(i)];
    if (seen >= target) {
      const double edge = std::exp(log_lo_ + (log_hi_ - log_lo_) * (i + 1) / n);
      return std::min(edge, max_);
    }
  }
  return max_;
}

MissionStatistics::MissionStatistics(double orbit_period_s, double control_period_s,
                                     long star_tracker_ticks_per_sample)
    : orbit_period_s_(orbit_period_s),
      dt_(control_period_s),
      st_ticks_per_sample_(std::max(1L, star_tracker_ticks_per_sample)) {
  s_.orbit_period_s = orbit_period_s;
  s_.control_period_s = control_period_s;
}

MissionStatistics missionStatistics(const PlantConfig& plant) {
  const double dt = plant.control_period_s;
  MissionStatistics stats(plant.orbitPeriod_s(), dt,
                          starTrackerTicksPerSample(plant.star_tracker, dt));
  const std::vector<Fault>& faults = plant.mission.faults.faults();
  if (!faults.empty()) {
    double first = faults.front().start_s;
    for (const Fault& f : faults) first = std::min(first, f.start_s);
    stats.setFaultStart(first);
  }
  stats.setWheelLimit(plant.wheels.max_momentum_Nms);
  return stats;
}

void MissionStatistics::setFaultStart(double t_s) { s_.fault_start_s = t_s; }

void MissionStatistics::setWheelLimit(double max_momentum_Nms) {
  s_.wheel_max_momentum_Nms = max_momentum_Nms;
}

void MissionStatistics::add(const TickRecord& r) {
  const Mode mode = r.command.mode;
  // A transition is a change of the commanded mode from the previous tick, so a record needs
  // no Transition (fsw/torque_command, which the graph's monitor reads, carries none).
  const std::optional<Mode> from =
      last_mode_ && *last_mode_ != mode ? last_mode_ : std::optional<Mode>();
  last_mode_ = mode;
  s_.duration_s = r.t_s + dt_;
  addMomentum(r);
  addModes(r, mode, from);
  addAfterFault(r, mode);
  addPointing(r, mode);
  s_.peak_wheel_momentum_Nms =
      std::max(s_.peak_wheel_momentum_Nms, r.truth.h_rw_Nms.cwiseAbs().maxCoeff());
  s_.propellant_total_kg =
      r.truth.propellant_used_kg + r.actuators.propellant_rate_kg_s * dt_;  // after this tick
  if (slew_start_s_ < 0.0) s_.propellant_detumble_kg = s_.propellant_total_kg;
}

void MissionStatistics::addMomentum(const TickRecord& r) {
  // Daily momentum and propellant.
  const std::size_t day = static_cast<std::size_t>(r.t_s / kSecondsPerDay);
  if (s_.days.size() <= day) {
    s_.days.resize(day + 1);
    day_H_sum_ = 0.0;
    day_ticks_ = 0;
  }
  const double H = r.H_N_Nms.norm();
  const double h_peak = r.truth.h_rw_Nms.cwiseAbs().maxCoeff();
  MissionSummary::Day& d = s_.days[day];
  d.peak_wheel_momentum_Nms = std::max(d.peak_wheel_momentum_Nms, h_peak);
  d.H_N_max_Nms = std::max(d.H_N_max_Nms, H);
  day_H_sum_ += H;
  d.H_N_mean_Nms = day_H_sum_ / static_cast<double>(++day_ticks_);
  d.propellant_used_kg = r.truth.propellant_used_kg;
  if (day > 0) {
    s_.peak_wheel_momentum_after_first_day_Nms =
        std::max(s_.peak_wheel_momentum_after_first_day_Nms, h_peak);
  }
  if (r.t_s == 0.0) s_.H_N_start_Nms = H;
  s_.H_N_end_Nms = H;
}

void MissionStatistics::addModes(const TickRecord& r, Mode mode, std::optional<Mode> from) {
  if (from) last_transition_s_ = r.t_s;
  ++s_.mode_ticks[static_cast<std::size_t>(mode)];
  const double w = r.truth.omega_BN_B.norm() * kRadToDeg;
  if (s_.detumble_time_to_1deg_s < 0.0 && w < 1.0) s_.detumble_time_to_1deg_s = r.t_s;
  if (from) {
    ++s_.transitions;
    if (*from == Mode::DETUMBLE_FINE && s_.rate_after_fine_deg_s < 0.0) {
      s_.rate_after_fine_deg_s = w;
    }
    if (mode == Mode::DESATURATION) ++s_.desaturations;
    if (mode == Mode::SAFE) {
      if (s_.safe_entries++ == 0) s_.first_safe_entry_s = r.t_s;
    }
    s_.final_mode_reason = r.command.transition ? r.command.transition->reason : std::string();
    if (isPointingMode(*from) && isPointingMode(mode)) last_nominal_switch_s_ = r.t_s;
  }
  s_.final_mode = modeName(mode);
  for (const FaultDeclaration& d : r.fault_events) {
    s_.fault_declarations.push_back({r.t_s, toString(d.kind), d.unit});
  }
}

void MissionStatistics::addAfterFault(const TickRecord& r, Mode mode) {
  const bool after_fault = s_.fault_start_s >= 0.0 && r.t_s >= s_.fault_start_s;
  if (!after_fault) return;
  if (propellant_at_fault_kg_ < 0.0) propellant_at_fault_kg_ = r.truth.propellant_used_kg;
  if (s_.gyro_propagation_after_fault_s < 0.0 &&
      r.estimate.attitude_source == AttitudeSource::GYRO_PROPAGATION) {
    s_.gyro_propagation_after_fault_s = r.t_s;
  }
  // The mission's own re-pointings (Sun <-> Earth at the eclipse, a desaturation) are not
  // the fault's: their first steady_after_s do not count; SAFE's re-pointing does.
  const bool own_repointing =
      mode != Mode::SAFE && r.t_s - last_nominal_switch_s_ <= s_.steady_after_s;
  if (std::isfinite(r.true_error_angle_rad) && !own_repointing &&
      r.true_error_angle_rad * kRadToDeg >= 1.0) {
    last_bad_after_fault_s_ = r.t_s;
  }
}

void MissionStatistics::addPointing(const TickRecord& r, Mode mode) {
  const std::size_t m = static_cast<std::size_t>(mode);
  if (mode == Mode::SLEW && propellant_at_slew_kg_ < 0.0) {
    propellant_at_slew_kg_ = r.truth.propellant_used_kg;
    slew_start_s_ = r.t_s;
    s_.propellant_detumble_kg = r.truth.propellant_used_kg;
  }
  if (std::isfinite(r.true_error_angle_rad)) {
    const double e = r.true_error_angle_rad * kRadToDeg;
    error_by_mode_[m].add(e);
    if (r.t_s - last_transition_s_ > s_.steady_after_s) steady_error_by_mode_[m].add(e);
    if (isPointingMode(mode) && mode != Mode::SLEW) pointing_error_.add(e);  // after the slew
  }
  if (slew_start_s_ >= 0.0) {
    if (std::lround(r.t_s / dt_) % st_ticks_per_sample_ == 0) {
      ++st_samples_;
      if (r.star_tracker.valid) ++st_valid_;
    }
    if (std::isfinite(r.estimation_error_rad))
      estimation_error_.add(r.estimation_error_rad * kRadToDeg);
  }
}

MissionSummary MissionStatistics::summary() const {
  MissionSummary s = s_;
  for (int m = 0; m < kModeCount; ++m) {
    const StreamingStats& e = error_by_mode_[static_cast<std::size_t>(m)];
    s.error_mean_deg[static_cast<std::size_t>(m)] = e.mean();
    s.error_p95_deg[static_cast<std::size_t>(m)] = e.quantile(0.95);
    s.error_max_deg[static_cast<std::size_t>(m)] = e.max();
    const StreamingStats& st = steady_error_by_mode_[static_cast<std::size_t>(m)];
    s.steady_error_mean_deg[static_cast<std::size_t>(m)] = st.mean();
    s.steady_error_p95_deg[static_cast<std::size_t>(m)] = st.quantile(0.95);
    s.steady_error_max_deg[static_cast<std::size_t>(m)] = st.max();
    s.steady_ticks[static_cast<std::size_t>(m)] = st.count();
  }
  s.pointing_error_mean_deg = pointing_error_.mean();
  s.pointing_error_p95_deg = pointing_error_.quantile(0.95);
  s.pointing_error_max_deg = pointing_error_.max();
  s.estimation_error_mean_deg = estimation_error_.mean();
  s.estimation_error_p95_deg = estimation_error_.quantile(0.95);
  s.estimation_error_max_deg = estimation_error_.max();
  if (slew_start_s_ >= 0.0) {
    s.pointing_duration_s = s.duration_s - slew_start_s_;
    s.propellant_pointing_kg = s.propellant_total_kg - propellant_at_slew_kg_;
    if (s.pointing_duration_s > 0.0) {
      s.propellant_per_orbit_kg =
          s.propellant_pointing_kg * orbit_period_s_ / s.pointing_duration_s;
    }
  }
  s.star_tracker_availability = st_samples_ ? static_cast<double>(st_valid_) / st_samples_ : 0.0;
  if (s.fault_start_s >= 0.0 && propellant_at_fault_kg_ >= 0.0) {
    s.propellant_after_fault_kg = s.propellant_total_kg - propellant_at_fault_kg_;
    s.pointing_restored_after_fault_s =
        last_bad_after_fault_s_ < 0.0 ? 0.0 : last_bad_after_fault_s_ + dt_ - s.fault_start_s;
  }
  return s;
}

namespace {

// printf into a growing text.
class Text {
 public:
  template <class... Args>
  void add(const char* fmt, Args... args) {
    char line[256];
    std::snprintf(line, sizeof(line), fmt, args...);
    out_ += line;
  }
  std::string str() const { return out_; }

 private:
  std::string out_;
};

void addRates(Text& t, const MissionSummary& s) {
  const ReportReference& ref = kReportReference;
  t.add("  simulated                  %10.1f s (%.2f orbits of %.2f s)\n", s.duration_s,
        s.duration_s / s.orbit_period_s, s.orbit_period_s);
  if (s.detumble_time_to_1deg_s >= 0.0) {
    t.add("  detumble to |w| < 1 deg/s  %10.1f s        (report: %s)\n", s.detumble_time_to_1deg_s,
          ref.detumble_time);
  } else {
    t.add("  detumble to |w| < 1 deg/s  not reached    (report: %s)\n", ref.detumble_time);
  }
  if (s.rate_after_fine_deg_s >= 0.0) {
    t.add("  |w| after the fine phase   %10.4f deg/s    (report: %s)\n", s.rate_after_fine_deg_s,
          ref.rate_after_fine);
  } else {
    t.add("  |w| after the fine phase   not reached    (report: %s)\n", ref.rate_after_fine);
  }
}

void addErrorAngles(Text& t, const MissionSummary& s) {
  t.add("  error angle [deg]           mean      p95       max      time [s]\n");
  for (Mode m : allModes()) {
    const std::size_t i = static_cast<std::size_t>(m);
    if (s.mode_ticks[i] == 0) continue;
    const double time_s = s.mode_ticks[i] * s.control_period_s;
    if (!isPointingMode(m)) {  // no attitude target: no error angle
      t.add("    %-16s %9s %9s %9s %10.1f\n", modeName(m), "n/a", "n/a", "n/a", time_s);
    } else {
      t.add("    %-16s %9.4f %9.4f %9.4f %10.1f\n", modeName(m), s.error_mean_deg[i],
            s.error_p95_deg[i], s.error_max_deg[i], time_s);
    }
  }
  if (s.pointing_duration_s > 0.0) {
    t.add("    %-16s %9.4f %9.4f %9.4f\n", "pointing (all)", s.pointing_error_mean_deg,
          s.pointing_error_p95_deg, s.pointing_error_max_deg);
  }
}

void addPropellant(Text& t, const MissionSummary& s) {
  t.add("  propellant total           %10.4f g\n", s.propellant_total_kg * 1e3);
  t.add("    detumbling               %10.4f g%s\n", s.propellant_detumble_kg * 1e3,
        s.pointing_duration_s > 0.0 ? "" : "        (still detumbling)");
  if (s.pointing_duration_s > 0.0) {
    t.add("    per orbit of pointing    %10.4f g        (report: %s)\n",
          s.propellant_per_orbit_kg * 1e3, kReportReference.propellant_per_orbit);
  } else {
    t.add(
        "    per orbit of pointing           n/a        (no pointing yet: the run ends before "
        "the first SLEW)\n");
  }
}

void addSteadyState(Text& t, const MissionSummary& s) {
  const auto ticks = [&s](Mode m) { return s.steady_ticks[static_cast<std::size_t>(m)]; };
  if (ticks(Mode::SUN_POINTING) + ticks(Mode::EARTH_POINTING) == 0) return;
  t.add("  steady state (> %.0f s after a mode change)\n", s.steady_after_s);
  for (Mode m : {Mode::SUN_POINTING, Mode::EARTH_POINTING}) {
    const std::size_t i = static_cast<std::size_t>(m);
    if (s.steady_ticks[i] == 0) continue;
    t.add("    %-16s %9.4f %9.4f %9.4f %10.1f\n", modeName(m), s.steady_error_mean_deg[i],
          s.steady_error_p95_deg[i], s.steady_error_max_deg[i],
          s.steady_ticks[i] * s.control_period_s);
  }
}

void addMomentumAndEstimation(Text& t, const MissionSummary& s) {
  if (s.wheel_max_momentum_Nms > 0.0) {
    t.add("  peak wheel momentum        %10.6f N m s  (limit %.3f)\n", s.peak_wheel_momentum_Nms,
          s.wheel_max_momentum_Nms);
  } else {
    t.add("  peak wheel momentum        %10.6f N m s\n", s.peak_wheel_momentum_Nms);
  }
  if (s.days.size() > 1) {
    t.add("    after the first day      %10.6f N m s\n", s.peak_wheel_momentum_after_first_day_Nms);
  }
  t.add("  |H_N| first / last tick    %10.3e / %.3e N m s\n", s.H_N_start_Nms, s.H_N_end_Nms);
  t.add("  desaturations              %10ld\n", s.desaturations);
  if (s.pointing_duration_s > 0.0) {
    t.add("  star tracker availability  %10.2f %%      (from the first SLEW on)\n",
          100.0 * s.star_tracker_availability);
    t.add("  estimation error [deg]     mean %.5f  p95 %.5f  max %.5f (from the first SLEW on)\n",
          s.estimation_error_mean_deg, s.estimation_error_p95_deg, s.estimation_error_max_deg);
  } else {
    t.add("  star tracker availability         n/a      (counted from the first SLEW on)\n");
    t.add("  estimation error                  n/a      (counted from the first SLEW on)\n");
  }
}

}  // namespace

std::string formatSummary(const MissionSummary& s, const std::string& title) {
  Text t;
  t.add("== %s ==\n", title.c_str());
  addRates(t, s);
  addErrorAngles(t, s);
  addPropellant(t, s);
  addSteadyState(t, s);
  addMomentumAndEstimation(t, s);
  return t.str();
}

std::string formatProgress(const std::string& title, double t_s, double t_end_s, Mode mode,
                           double error_rad, double omega_rad_s, double sim_per_wall) {
  char what[64], line[256];
  if (std::isfinite(error_rad)) {
    std::snprintf(what, sizeof(what), "error %9.4f deg", error_rad * kRadToDeg);
  } else {
    std::snprintf(what, sizeof(what), "|w| %9.4f deg/s", omega_rad_s * kRadToDeg);
  }
  std::snprintf(line, sizeof(line), "[%s] t = %8.1f / %.1f s  mode %-15s  %s  %.0fx real time\n",
                title.c_str(), t_s, t_end_s, modeName(mode), what, sim_per_wall);
  return line;
}

std::string formatGraphFooter(long seen, long ticks, double sim_s, double wall_s) {
  char text[200];
  std::snprintf(text, sizeof(text),
                "  ticks seen by the monitor  %10ld of %ld\n  speed                      %10.0f "
                "sim-s per wall-s (%.1f s wall)\n",
                seen, ticks, sim_s / std::max(wall_s, 1e-9), wall_s);
  return text;
}

}  // namespace adcs
