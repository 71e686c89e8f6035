// The mission summary as JSON (adcs_sim --summary-json, adcs_bag_metrics, the campaign's and
// the bag analysis's metrics): one key set, built with nlohmann::json from the core's
// MissionSummary and written in one fixed layout.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "cubesat_adcs/core/mission/statistics.h"

namespace adcs::report {

/// The summary's keys in their order. Numbers are doubles rounded to 9 significant digits
/// (the days' to 6), counts integers; a metric that does not apply (e.g. no pointing yet, no
/// fault) is null.
nlohmann::ordered_json summaryJson(const MissionSummary& s);

/// One line of JSON: ", " and ": " separators, doubles as printf "%.9g", integers in full,
/// strings escaped by nlohmann; NaN and infinities as null.
std::string writeJson(const nlohmann::ordered_json& j);

/// writeJson(summaryJson(s)): the text adcs_sim writes with --summary-json (without the
/// final newline).
std::string summaryText(const MissionSummary& s);

/// The report's numbers, kReportReference (the one table of them), as formatSummary prints
/// them: {"detumble_time", "rate_after_fine", "propellant_per_orbit"}, each a string.
/// adcs_bag_metrics --report-reference writes it for the bag analysis's summary.
nlohmann::ordered_json reportReferenceJson();

}  // namespace adcs::report
