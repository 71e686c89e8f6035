// adcs_sim: the whole mission in one process without ROS (same core components, same tick
// order and config files as the node graph), for long runs and Monte Carlo.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "cubesat_adcs/core/mission/desaturation_log.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/mission/statistics.h"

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

void writeHeader(std::FILE* f) {
  std::fprintf(f,
               "t,mode,wx,wy,wz,a11,a12,a13,a21,a22,a23,a31,a32,a33,"
               "est_valid,est_source,est_a11,est_a12,est_a13,est_a21,est_a22,est_a23,est_a31,"
               "est_a32,est_a33,est_wx,est_wy,est_wz,d_est_x,d_est_y,d_est_z,"
               "error_deg,est_error_deg,tc_x,tc_y,tc_z,tp_x,tp_y,tp_z,u1,u2,u3,u4,"
               "h1,h2,h3,h4,propellant_g,lit_fraction,st_valid,sun_in_fov,"
               "gg_x,gg_y,gg_z,ad_x,ad_y,ad_z,mf_x,mf_y,mf_z,srp_x,srp_y,srp_z,"
               "H_N_x,H_N_y,H_N_z,bias_x,bias_y,bias_z,est_bias_x,est_bias_y,est_bias_z,"
               "sigma_x_deg,sigma_y_deg,sigma_z_deg,res_x,res_y,res_z,res_bound\n");
}

void writeRow(std::FILE* f, const TickRecord& r) {
  std::fprintf(f, "%.3f,%s", r.t_s, modeName(r.command.mode));
  auto v3 = [f](const Vec3& v) { std::fprintf(f, ",%.9e,%.9e,%.9e", v.x(), v.y(), v.z()); };
  auto m3 = [f](const Mat3& A) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) std::fprintf(f, ",%.12f", A(i, j));
    }
  };
  v3(r.truth.omega_BN_B);
  m3(r.truth.A_BN);
  std::fprintf(f, ",%d,%d", r.estimate.attitude_valid ? 1 : 0,
               static_cast<int>(r.estimate.attitude_source));
  m3(r.estimate.A_BN);
  v3(r.estimate.omega_BN_B);
  v3(r.estimate.d_est_B);
  std::fprintf(f, ",%.6e,%.6e", r.true_error_angle_rad * kRadToDeg,
               r.estimation_error_rad * kRadToDeg);
  v3(r.command.T_c_B);
  v3(r.actuators.T_p_B);
  for (bool on : r.actuators.jet_on) std::fprintf(f, ",%d", on ? 1 : 0);
  for (int i = 0; i < 4; ++i) std::fprintf(f, ",%.9e", r.truth.h_rw_Nms(i));
  std::fprintf(f, ",%.9f,%.3f,%d,%d", r.truth.propellant_used_kg * 1e3, r.environment.lit_fraction,
               r.star_tracker.valid ? 1 : 0, r.star_tracker.sun_in_fov ? 1 : 0);
  v3(r.disturbances.gg_B);
  v3(r.disturbances.ad_B);
  v3(r.disturbances.mf_B);
  v3(r.disturbances.srp_B);
  v3(r.H_N_Nms);
  v3(r.gyro_bias_true_B);
  v3(r.estimate.gyro_bias_B);
  const Vec3 sigma_deg = r.estimate.attitude_covariance_rad2.diagonal().cwiseSqrt() * kRadToDeg;
  std::fprintf(f, ",%.6e,%.6e,%.6e", sigma_deg.x(), sigma_deg.y(), sigma_deg.z());
  v3(r.estimate.torque_residual_B);
  std::fprintf(f, ",%.6e", r.estimate.torque_residual_bound_Nm);
  std::fputc('\n', f);
}

int run(const cli::Args& args) {
  if (args.has("modes-dot")) {
    std::fputs(ModeMachine::toDot().c_str(), stdout);
    return 0;
  }
  const MapParamSource config = cli::loadConfiguration(args, ADCS_CONFIG_DIR);
  PlantConfig plant = loadPlantConfig(config);
  OnboardConfig onboard = loadOnboardConfig(config);
  if (args.has("estimator")) {
    try {
      onboard.estimator.type = parseEstimatorType(args.text("estimator", ""));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--estimator: ") + e.what());
    }
  }
  if (args.has("fault")) {
    std::istringstream specs(args.text("fault", ""));
    std::string spec;
    while (std::getline(specs, spec, ';')) {
      try {
        plant.mission.faults.add(parseFault(spec));
      } catch (const std::invalid_argument& e) {
        throw cli::UsageError(std::string("--fault: ") + e.what());
      }
    }
  }
  ActuatorConfig actuators = ActuatorConfig::kWheelsAndJets;
  try {
    actuators = parseActuatorConfig(args.text("actuators", "wheels_and_jets"));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--actuators: ") + e.what());
  }
  const std::uint64_t seed = static_cast<std::uint64_t>(
      args.integer("seed", static_cast<int>(plant.mission.seed), 0, 2147483647));
  plant.mission.seed = seed;
  if (args.has("duration")) plant.mission.duration_s = args.positiveNumber("duration", 1.0);
  if (args.has("config-out")) {
    // What each side read (the views of the configuration), with the flags applied on top.
    MapParamSource plant_view = sideView(config, ConfigSide::kPlant);
    plant_view.set("mission/seed", static_cast<double>(plant.mission.seed));
    plant_view.set("mission/duration_s", plant.duration_s());
    MapParamSource onboard_view = sideView(config, ConfigSide::kOnboard);
    onboard_view.set("estimator/type", std::string(toString(onboard.estimator.type)));
    const std::string path = args.text("config-out", "");
    std::FILE* c = std::fopen(path.c_str(), "w");
    if (c == nullptr) throw cli::UsageError("--config-out: cannot open '" + path + "'");
    std::fprintf(c, "{\"plant\": %s, \"onboard\": %s, \"actuators\": \"%s\"}\n",
                 toJson(plant_view).c_str(), toJson(onboard_view).c_str(),
                 toString(actuators).c_str());
    std::fclose(c);
  }
  MissionSimulation sim(plant, onboard, actuators);
  const double duration = plant.duration_s();
  const double dt = sim.controlPeriod_s();
  const long ticks = sim.ticks();
  const long every = args.has("out-every")
                         ? std::max(1L, std::lround(args.positiveNumber("out-every", 1.0) / dt))
                         : 1;
  std::FILE* out = nullptr;
  const std::string path = args.text("out", "");
  if (path == "-") {
    out = stdout;
  } else if (!path.empty()) {
    out = std::fopen(path.c_str(), "w");
    if (out == nullptr) throw cli::UsageError("--out: cannot open '" + path + "' for writing");
  }
  if (out != nullptr) writeHeader(out);
  MissionStatistics stats(sim.orbitPeriod_s(), dt,
                          starTrackerTicksPerSample(plant.star_tracker, dt));
  if (!plant.mission.faults.faults().empty()) {
    double first = plant.mission.faults.faults().front().start_s;
    for (const Fault& f : plant.mission.faults.faults()) first = std::min(first, f.start_s);
    stats.setFaultStart(first);
  }
  const bool quiet = args.has("quiet");
  DesaturationLog desat(plant.wheels.A_rw, dt);
  const std::string desat_path = args.text("desat-log", "");
  std::FILE* desat_out = desat_path.empty() ? nullptr : std::fopen(desat_path.c_str(), "w");
  if (!desat_path.empty() && desat_out == nullptr) {
    throw cli::UsageError("--desat-log: cannot open '" + desat_path + "' for writing");
  }
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  for (long k = 0; k < ticks; ++k) {
    const TickRecord r = sim.tick();
    stats.add(r);
    if (desat_out != nullptr) desat.add(r);
    if (out != nullptr && (k % every == 0 || k + 1 == ticks)) writeRow(out, r);
    if (r.command.transition && !quiet) {
      std::fprintf(stderr, "adcs_sim: t=%9.1f s  %s -> %s: %s\n", r.t_s,
                   modeName(r.command.transition->from), modeName(r.command.transition->to),
                   r.command.transition->reason.c_str());
    }
    for (const FaultDeclaration& event : r.fault_events) {
      if (!quiet) {
        std::fprintf(stderr, "adcs_sim: t=%9.1f s  fault detection: %s\n", r.t_s,
                     event.text.c_str());
      }
    }
    if ((k & 1023) == 0 && !quiet) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() > 3.0) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - wall0).count();
        std::fprintf(stderr,
                     "adcs_sim: t=%9.1f / %.1f s  mode %-15s error %8.4f deg  %.0fx real time\n",
                     r.t_s, duration, modeName(r.command.mode), r.true_error_angle_rad * kRadToDeg,
                     r.t_s / wall);
      }
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (out != nullptr && out != stdout) std::fclose(out);
  if (desat_out != nullptr) {
    std::fputs(DesaturationLog::csvHeader().c_str(), desat_out);
    for (const DesaturationWindow& w : desat.windows()) {
      std::fputs(DesaturationLog::csvRow(w).c_str(), desat_out);
    }
    std::fclose(desat_out);
  }
  const MissionSummary summary = stats.summary();
  if (args.has("summary-json")) {
    const std::string json_path = args.text("summary-json", "");
    std::FILE* j = std::fopen(json_path.c_str(), "w");
    if (j == nullptr) throw cli::UsageError("--summary-json: cannot open '" + json_path + "'");
    std::fprintf(j, "%s\n", toJson(summary).c_str());
    std::fclose(j);
  }
  std::fprintf(stderr, "%s",
               formatSummary(summary, "adcs_sim, actuators " + toString(actuators) + ", seed " +
                                          std::to_string(seed))
                   .c_str());
  std::fprintf(stderr, "  speed                      %10.0f sim-s per wall-s (%.2f s wall)\n",
               wall > 0 ? duration / wall : 0.0, wall);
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
