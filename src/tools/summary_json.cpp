#include "summary_json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace adcs::report {

namespace {

using nlohmann::ordered_json;

// v rounded to `digits` significant digits, as printf "%.<digits>g" prints it (NaN stays NaN).
double rounded(double v, int digits) {
  if (!std::isfinite(v)) return v;
  char text[64];
  std::snprintf(text, sizeof(text), "%.*g", digits, v);
  return std::strtod(text, nullptr);
}

// A number key: rounded to 9 digits; null when not finite (the "does not apply" of toJson).
ordered_json number(double v, int digits = 9) {
  return std::isfinite(v) ? ordered_json(rounded(v, digits)) : ordered_json(nullptr);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void addModes(ordered_json& j, const MissionSummary& s) {
  for (Mode m : allModes()) {
    const std::size_t i = static_cast<std::size_t>(m);
    if (s.mode_ticks[i] == 0) continue;
    const std::string name = modeName(m);
    j[name + "_time_s"] = number(s.mode_ticks[i] * s.control_period_s);
    if (!isPointingMode(m)) continue;  // no attitude target: no error angle
    j[name + "_error_mean_deg"] = number(s.error_mean_deg[i]);
    j[name + "_error_p95_deg"] = number(s.error_p95_deg[i]);
    j[name + "_error_max_deg"] = number(s.error_max_deg[i]);
    if (s.steady_ticks[i] > 0) {
      j[name + "_steady_error_mean_deg"] = number(s.steady_error_mean_deg[i]);
      j[name + "_steady_error_p95_deg"] = number(s.steady_error_p95_deg[i]);
      j[name + "_steady_error_max_deg"] = number(s.steady_error_max_deg[i]);
    }
  }
}

void addFaults(ordered_json& j, const MissionSummary& s) {
  j["safe_entries"] = s.safe_entries;
  j["first_safe_entry_s"] = number(s.first_safe_entry_s >= 0.0 ? s.first_safe_entry_s : kNaN);
  j["fault_declaration_count"] = s.fault_declarations.size();
  const bool fault = s.fault_start_s >= 0.0;
  j["fault_start_s"] = number(fault ? s.fault_start_s : kNaN);
  j["gyro_propagation_after_fault_s"] =
      number(s.gyro_propagation_after_fault_s >= 0.0 ? s.gyro_propagation_after_fault_s : kNaN);
  j["pointing_restored_after_fault_s"] = number(fault ? s.pointing_restored_after_fault_s : kNaN);
  j["propellant_after_fault_g"] = number(fault ? s.propellant_after_fault_kg * 1e3 : kNaN);
  j["final_mode"] = s.final_mode;
  j["final_mode_reason"] = s.final_mode_reason;
  ordered_json declarations = ordered_json::array();
  for (const MissionSummary::Declaration& d : s.fault_declarations) {
    declarations.push_back({{"t_s", number(d.t_s)}, {"kind", d.kind}, {"unit", d.unit}});
  }
  j["fault_declarations"] = declarations;
}

ordered_json days(const MissionSummary& s) {
  ordered_json out = ordered_json::array();
  for (const MissionSummary::Day& d : s.days) {
    out.push_back({{"peak_wheel_momentum_nms", number(d.peak_wheel_momentum_Nms, 6)},
                   {"H_N_mean_nms", number(d.H_N_mean_Nms, 6)},
                   {"H_N_max_nms", number(d.H_N_max_Nms, 6)},
                   {"propellant_g", number(d.propellant_used_kg * 1e3, 6)}});
  }
  return out;
}

void write(std::string& out, const ordered_json& j) {
  char text[64];
  switch (j.type()) {
    case ordered_json::value_t::object: {
      out += '{';
      bool first = true;
      for (const auto& [key, value] : j.items()) {
        if (!first) out += ", ";
        first = false;
        out += ordered_json(key).dump() + ": ";
        write(out, value);
      }
      out += '}';
      break;
    }
    case ordered_json::value_t::array:
      out += '[';
      for (std::size_t i = 0; i < j.size(); ++i) {
        if (i) out += ", ";
        write(out, j[i]);
      }
      out += ']';
      break;
    case ordered_json::value_t::number_float:
      if (!std::isfinite(j.get<double>())) {
        out += "null";
      } else {
        std::snprintf(text, sizeof(text), "%.9g", j.get<double>());
        out += text;
      }
      break;
    default:  // strings, integers, booleans, null: nlohmann's own text
      out += j.dump();
  }
}

}  // namespace

nlohmann::ordered_json summaryJson(const MissionSummary& s) {
  ordered_json j;
  j["duration_s"] = number(s.duration_s);
  j["orbit_period_s"] = number(s.orbit_period_s);
  j["detumble_time_s"] = number(s.detumble_time_to_1deg_s);
  j["rate_after_fine_deg_s"] = number(s.rate_after_fine_deg_s);
  addModes(j, s);
  j["pointing_error_mean_deg"] = number(s.pointing_error_mean_deg);
  j["pointing_error_p95_deg"] = number(s.pointing_error_p95_deg);
  j["pointing_error_max_deg"] = number(s.pointing_error_max_deg);
  j["propellant_total_g"] = number(s.propellant_total_kg * 1e3);
  j["propellant_detumble_g"] = number(s.propellant_detumble_kg * 1e3);
  j["propellant_per_orbit_g"] =
      number(s.pointing_duration_s > 0.0 ? s.propellant_per_orbit_kg * 1e3 : kNaN);
  j["peak_wheel_momentum_nms"] = number(s.peak_wheel_momentum_Nms);
  j["peak_wheel_momentum_after_first_day_nms"] = number(s.peak_wheel_momentum_after_first_day_Nms);
  j["star_tracker_availability"] = number(s.star_tracker_availability);
  j["estimation_error_mean_deg"] = number(s.estimation_error_mean_deg);
  j["estimation_error_p95_deg"] = number(s.estimation_error_p95_deg);
  j["estimation_error_max_deg"] = number(s.estimation_error_max_deg);
  j["H_N_start_nms"] = number(s.H_N_start_Nms);
  j["H_N_end_nms"] = number(s.H_N_end_Nms);
  j["desaturations"] = s.desaturations;
  j["transitions"] = s.transitions;
  addFaults(j, s);
  j["days"] = days(s);
  return j;
}

std::string writeJson(const nlohmann::ordered_json& j) {
  std::string out;
  write(out, j);
  return out;
}

std::string summaryText(const MissionSummary& s) { return writeJson(summaryJson(s)); }

ordered_json reportReferenceJson() {
  const ReportReference& ref = kReportReference;
  return {{"detumble_time", ref.detumble_time},
          {"rate_after_fine", ref.rate_after_fine},
          {"propellant_per_orbit", ref.propellant_per_orbit}};
}

}  // namespace adcs::report
