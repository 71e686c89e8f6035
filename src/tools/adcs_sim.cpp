// adcs_sim: the whole mission in one process without ROS (same core components, same tick
// order and config files as the node graph), for long runs and Monte Carlo.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>

#include "cli.h"
#include "cubesat_adcs/core/mission/desaturation_log.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/mission/statistics.h"
#include "summary_json.h"

namespace {

using namespace adcs;

const std::vector<cli::FlagSpec> kFlags = {
    {"config", true, "configuration directory (default: $ADCS_CONFIG_DIR or the package's)"},
    {"actuators", true, "jets | wheels_and_jets (default wheels_and_jets)"},
    {"estimator", true, "mekf | wahba (default: config estimator/type)"},
    {"duration", true, "simulated time [s] (default: config, 0 = detumble + two orbits)"},
    {"seed", true, "run seed (default: config mission/seed)"},
    {"fault", true,
     "inject faults, ';'-separated, as in config mission/faults, e.g. \"wheel_failed unit=2 "
     "start=4000\" (added to the config's)"},
    {"out", true, "CSV file, '-' for stdout (default: none)"},
    {"out-every", true, "CSV row interval [s] (default: every tick)"},
    {"csv-columns", false, "print the CSV's columns (name, unit) and exit"},
    {"desat-log", true,
     "CSV, one row per desaturation window: wheel momentum at its start and end, propellant, "
     "and each torque's ECI impulse since the previous window (docs/results.md)"},
    {"summary-json", true, "write the mission summary (metrics, daily momentum) as JSON here"},
    {"config-out", true,
     "write the configuration each side used (after overrides and flags) as JSON here: "
     "{\"plant\": {key: value}, \"onboard\": {...}}"},
    {"quiet", false, "no progress lines"},
    {"modes-dot", false, "print the mode machine as Graphviz (docs/modes.dot) and exit"},
    {"help", false, "print this help"},
};

// ---- the CSV (--out): one table of columns, for the header and each row

struct CsvColumn {
  std::string name;
  std::string unit;
  const char* format;  ///< printf format of the value
  std::function<double(const TickRecord&)> value;
  const char* (*text)(const TickRecord&) = nullptr;  ///< a text column instead of a number
};

using Vec3Of = std::function<Vec3(const TickRecord&)>;
using Mat3Of = std::function<Mat3(const TickRecord&)>;

// Columns <prefix>x<suffix>, <prefix>y<suffix>, <prefix>z<suffix> of a vector.
void vec3(std::vector<CsvColumn>& c, const std::string& prefix, const std::string& suffix,
          const std::string& unit, const char* format, const Vec3Of& v) {
  for (int i = 0; i < 3; ++i) {
    c.push_back({prefix + "xyz"[i] + suffix, unit, format,
                 [v, i](const TickRecord& r) { return v(r)(i); }});
  }
}

// Columns <prefix>11 .. <prefix>33 of a DCM, row by row.
void mat3(std::vector<CsvColumn>& c, const std::string& prefix, const Mat3Of& m) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      c.push_back({prefix + std::to_string(i + 1) + std::to_string(j + 1), "1", "%.12f",
                   [m, i, j](const TickRecord& r) { return m(r)(i, j); }});
    }
  }
}

// Columns <prefix>1 .. <prefix>4, one per jet or wheel.
void units4(std::vector<CsvColumn>& c, const std::string& prefix, const std::string& unit,
            const char* format, const std::function<double(const TickRecord&, int)>& v) {
  for (int i = 0; i < 4; ++i) {
    c.push_back({prefix + std::to_string(i + 1), unit, format,
                 [v, i](const TickRecord& r) { return v(r, i); }});
  }
}

double flag(bool b) { return b ? 1.0 : 0.0; }

void addTruthColumns(std::vector<CsvColumn>& c) {
  c.push_back({"t", "s", "%.3f", [](const TickRecord& r) { return r.t_s; }});
  c.push_back(
      {"mode", "name", "", nullptr, [](const TickRecord& r) { return modeName(r.command.mode); }});
  vec3(c, "w", "", "rad/s", "%.9e", [](const TickRecord& r) { return r.truth.omega_BN_B; });
  mat3(c, "a", [](const TickRecord& r) { return r.truth.A_BN; });
  c.push_back({"est_valid", "0/1", "%.0f",
               [](const TickRecord& r) { return flag(r.estimate.attitude_valid); }});
  c.push_back({"est_source", "AttitudeSource", "%.0f", [](const TickRecord& r) {
                 return static_cast<double>(static_cast<int>(r.estimate.attitude_source));
               }});
  mat3(c, "est_a", [](const TickRecord& r) { return r.estimate.A_BN; });
  vec3(c, "est_w", "", "rad/s", "%.9e", [](const TickRecord& r) { return r.estimate.omega_BN_B; });
  vec3(c, "d_est_", "", "N m", "%.9e", [](const TickRecord& r) { return r.estimate.d_est_B; });
  c.push_back({"error_deg", "deg", "%.6e",
               [](const TickRecord& r) { return r.true_error_angle_rad * kRadToDeg; }});
  c.push_back({"est_error_deg", "deg", "%.6e",
               [](const TickRecord& r) { return r.estimation_error_rad * kRadToDeg; }});
}

void addActuatorColumns(std::vector<CsvColumn>& c) {
  vec3(c, "tc_", "", "N m", "%.9e", [](const TickRecord& r) { return r.command.T_c_B; });
  vec3(c, "tp_", "", "N m", "%.9e", [](const TickRecord& r) { return r.actuators.T_p_B; });
  units4(c, "u", "0/1", "%.0f", [](const TickRecord& r, int i) {
    return flag(r.actuators.jet_on[static_cast<std::size_t>(i)]);
  });
  units4(c, "h", "N m s", "%.9e", [](const TickRecord& r, int i) { return r.truth.h_rw_Nms(i); });
  c.push_back({"propellant_g", "g", "%.9f",
               [](const TickRecord& r) { return r.truth.propellant_used_kg * 1e3; }});
  c.push_back({"lit_fraction", "1", "%.3f",
               [](const TickRecord& r) { return r.environment.lit_fraction; }});
  c.push_back(
      {"st_valid", "0/1", "%.0f", [](const TickRecord& r) { return flag(r.star_tracker.valid); }});
  c.push_back({"sun_in_fov", "0/1", "%.0f",
               [](const TickRecord& r) { return flag(r.star_tracker.sun_in_fov); }});
}

void addEnvironmentColumns(std::vector<CsvColumn>& c) {
  vec3(c, "gg_", "", "N m", "%.9e", [](const TickRecord& r) { return r.disturbances.gg_B; });
  vec3(c, "ad_", "", "N m", "%.9e", [](const TickRecord& r) { return r.disturbances.ad_B; });
  vec3(c, "mf_", "", "N m", "%.9e", [](const TickRecord& r) { return r.disturbances.mf_B; });
  vec3(c, "srp_", "", "N m", "%.9e", [](const TickRecord& r) { return r.disturbances.srp_B; });
  vec3(c, "H_N_", "", "N m s", "%.9e", [](const TickRecord& r) { return r.H_N_Nms; });
  vec3(c, "bias_", "", "rad/s", "%.9e", [](const TickRecord& r) { return r.gyro_bias_true_B; });
  vec3(c, "est_bias_", "", "rad/s", "%.9e",
       [](const TickRecord& r) { return r.estimate.gyro_bias_B; });
  vec3(c, "sigma_", "_deg", "deg", "%.6e", [](const TickRecord& r) -> Vec3 {
    return r.estimate.attitude_covariance_rad2.diagonal().cwiseSqrt() * kRadToDeg;
  });
  vec3(c, "res_", "", "N m", "%.9e",
       [](const TickRecord& r) { return r.estimate.torque_residual_B; });
  c.push_back({"res_bound", "N m", "%.6e",
               [](const TickRecord& r) { return r.estimate.torque_residual_bound_Nm; }});
}

const std::vector<CsvColumn>& csvColumns() {
  static const std::vector<CsvColumn> columns = [] {
    std::vector<CsvColumn> c;
    addTruthColumns(c);
    addActuatorColumns(c);
    addEnvironmentColumns(c);
    return c;
  }();
  return columns;
}

void writeHeader(std::FILE* f) {
  const std::vector<CsvColumn>& columns = csvColumns();
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::fprintf(f, "%s%s", i ? "," : "", columns[i].name.c_str());
  }
  std::fputc('\n', f);
}

void writeRow(std::FILE* f, const TickRecord& r) {
  const std::vector<CsvColumn>& columns = csvColumns();
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) std::fputc(',', f);
    if (columns[i].text != nullptr) {
      std::fputs(columns[i].text(r), f);
    } else {
      std::fprintf(f, columns[i].format, columns[i].value(r));
    }
  }
  std::fputc('\n', f);
}

// ---- the run

struct Setup {
  PlantConfig plant;
  OnboardConfig onboard;
  ActuatorConfig actuators = ActuatorConfig::kWheelsAndJets;
};

template <class Parse>
auto parsedFlag(const char* flag, Parse parse) {
  try {
    return parse();
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--") + flag + ": " + e.what());
  }
}

// The configuration with the flags applied; --config-out written.
Setup configure(const cli::Args& args) {
  const MapParamSource config = cli::loadConfiguration(args, ADCS_CONFIG_DIR);
  Setup s{loadPlantConfig(config), loadOnboardConfig(config)};
  if (args.has("estimator")) {
    s.onboard.estimator.type =
        parsedFlag("estimator", [&] { return parseEstimatorType(args.text("estimator", "")); });
  }
  std::istringstream specs(args.text("fault", ""));
  for (std::string spec; std::getline(specs, spec, ';');) {
    s.plant.mission.faults.add(parsedFlag("fault", [&] { return parseFault(spec); }));
  }
  s.actuators = parsedFlag(
      "actuators", [&] { return parseActuatorConfig(args.text("actuators", "wheels_and_jets")); });
  s.plant.mission.seed = static_cast<std::uint64_t>(
      args.integer("seed", static_cast<int>(s.plant.mission.seed), 0, 2147483647));
  if (args.has("duration")) s.plant.mission.duration_s = args.positiveNumber("duration", 1.0);
  if (args.has("config-out")) {
    // What each side read (the views of the configuration), with the flags applied on top.
    MapParamSource plant_view = sideView(config, ConfigSide::kPlant);
    plant_view.set("mission/seed", static_cast<double>(s.plant.mission.seed));
    plant_view.set("mission/duration_s", s.plant.duration_s());
    MapParamSource onboard_view = sideView(config, ConfigSide::kOnboard);
    onboard_view.set("estimator/type", std::string(toString(s.onboard.estimator.type)));
    const std::string path = args.text("config-out", "");
    std::FILE* c = std::fopen(path.c_str(), "w");
    if (c == nullptr) throw cli::UsageError("--config-out: cannot open '" + path + "'");
    std::fprintf(c, "{\"plant\": %s, \"onboard\": %s, \"actuators\": \"%s\"}\n",
                 toJson(plant_view).c_str(), toJson(onboard_view).c_str(),
                 toString(s.actuators).c_str());
    std::fclose(c);
  }
  return s;
}

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

// The file of flag `flag` open for writing (none without the flag; '-' is stdout if allowed).
File outputFile(const cli::Args& args, const char* flag, bool stdout_allowed = false) {
  const std::string path = args.text(flag, "");
  if (path.empty()) return File(nullptr, std::fclose);
  if (path == "-" && stdout_allowed) return File(stdout, [](std::FILE*) { return 0; });
  File f(std::fopen(path.c_str(), "w"), std::fclose);
  if (f == nullptr) {
    throw cli::UsageError(std::string("--") + flag + ": cannot open '" + path + "' for writing");
  }
  return f;
}

// The run's log on stderr: transitions, fault declarations, a progress line every 3 s.
class Log {
 public:
  Log(bool quiet, double duration_s) : quiet_(quiet), duration_s_(duration_s) {}
  void tick(long k, const TickRecord& r) {
    if (quiet_) return;
    if (r.command.transition) {
      std::fprintf(stderr, "adcs_sim: t=%9.1f s  %s -> %s: %s\n", r.t_s,
                   modeName(r.command.transition->from), modeName(r.command.transition->to),
                   r.command.transition->reason.c_str());
    }
    for (const FaultDeclaration& event : r.fault_events) {
      std::fprintf(stderr, "adcs_sim: t=%9.1f s  fault detection: %s\n", r.t_s, event.text.c_str());
    }
    if ((k & 1023) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress_).count() <= 3.0) return;
    last_progress_ = now;
    std::fprintf(stderr,
                 "adcs_sim: t=%9.1f / %.1f s  mode %-15s error %8.4f deg  %.0fx real time\n", r.t_s,
                 duration_s_, modeName(r.command.mode), r.true_error_angle_rad * kRadToDeg,
                 r.t_s / wall_s());
  }
  double wall_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool quiet_;
  double duration_s_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_progress_ = start_;
};

void writeDesaturations(const DesaturationLog& desat, std::FILE* f) {
  std::fputs(DesaturationLog::csvHeader().c_str(), f);
  for (const DesaturationWindow& w : desat.windows()) {
    std::fputs(DesaturationLog::csvRow(w).c_str(), f);
  }
}

void printColumns() {
  for (const CsvColumn& c : csvColumns()) std::printf("%s %s\n", c.name.c_str(), c.unit.c_str());
}

int run(const cli::Args& args) {
  if (args.has("modes-dot")) {
    std::fputs(ModeMachine::toDot().c_str(), stdout);
    return 0;
  }
  if (args.has("csv-columns")) {
    printColumns();
    return 0;
  }
  const Setup setup = configure(args);
  MissionSimulation sim(setup.plant, setup.onboard, setup.actuators);
  const long ticks = sim.ticks();
  const long every =
      args.has("out-every")
          ? std::max(1L, std::lround(args.positiveNumber("out-every", 1.0) / sim.controlPeriod_s()))
          : 1;
  const File out = outputFile(args, "out", true);
  if (out != nullptr) writeHeader(out.get());
  File desat_out = outputFile(args, "desat-log");
  MissionStatistics stats = missionStatistics(setup.plant);
  DesaturationLog desat(setup.plant.wheels.A_rw, sim.controlPeriod_s());
  Log log(args.has("quiet"), setup.plant.duration_s());
  for (long k = 0; k < ticks; ++k) {
    const TickRecord r = sim.tick();
    stats.add(r);
    if (desat_out != nullptr) desat.add(r);
    if (out != nullptr && (k % every == 0 || k + 1 == ticks)) writeRow(out.get(), r);
    log.tick(k, r);
  }
  const double wall = log.wall_s();
  if (desat_out != nullptr) writeDesaturations(desat, desat_out.get());
  const MissionSummary summary = stats.summary();
  if (File json = outputFile(args, "summary-json")) {
    std::fprintf(json.get(), "%s\n", report::summaryText(summary).c_str());
  }
  std::fprintf(stderr, "%s",
               formatSummary(summary, "adcs_sim, actuators " + toString(setup.actuators) +
                                          ", seed " + std::to_string(setup.plant.mission.seed))
                   .c_str());
  std::fprintf(stderr, "  speed                      %10.0f sim-s per wall-s (%.2f s wall)\n",
               wall > 0 ? setup.plant.duration_s() / wall : 0.0, wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return adcs::cli::runFlagTool(
      "adcs_sim",
      "usage: adcs_sim [FLAGS]\nThe whole ADCS mission headless: truth, sensors, estimator, mode "
      "manager, allocator.\n",
      argc, argv, kFlags, run);
}
