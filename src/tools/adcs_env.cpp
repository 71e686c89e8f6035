// adcs_env: query the environment models (geomagnetic field, Sun, GMST, density) so a user
// can check them against other tools.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "cli.h"
#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/sun.h"
#include "cubesat_adcs/core/plant/atmosphere.h"
#include "cubesat_adcs/core/plant/igrf.h"

namespace {

using namespace adcs;

const std::vector<cli::FlagSpec> kFlags = {
    {"degree", true, "field: spherical-harmonic degree 1..13 (default: config igrf_degree)"},
    {"config", true, "configuration directory (default: $ADCS_CONFIG_DIR or the package's)"},
    {"help", false, "print this help"},
};

const char* kUsage =
    "usage: adcs_env COMMAND [ARGS] [FLAGS]\n"
    "commands:\n"
    "  field [--degree N]   read lines 'LAT_DEG LON_DEG R_KM ISO8601' on stdin (geocentric\n"
    "                       latitude, east longitude, radius from the Earth's centre, UTC);\n"
    "                       print 'B_north B_east B_down' in nT (local geocentric frame)\n"
    "  sun ISO8601          Sun direction in ECI (unit vector) and distance [km] (ERFA)\n"
    "  gmst ISO8601         Greenwich mean sidereal time [rad] (IAU 2006, UT1 = UTC)\n"
    "  density ALT_KM       atmospheric density of table 9 [kg/m^3]\n"
    "flags:\n";

int runField(const cli::Args& args, const ParamReader& env) {
  const IgrfModel model = IgrfModel::fromFile(env.filePath("igrf_file"),
                                              env.positive("igrf_reference_radius_km") * 1e3);
  const int degree =
      args.integer("degree", env.integer("igrf_degree", 1, kIgrfMaxDegree), 1, model.maxDegree());
  std::string line;
  int line_no = 0;
  int bad = 0;
  while (std::getline(std::cin, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream is(line);
    double lat = 0.0, lon = 0.0, r_km = 0.0;
    std::string when, extra;
    try {
      if (!(is >> lat >> lon >> r_km >> when) || (is >> extra)) {
        throw std::invalid_argument("expected 'LAT_DEG LON_DEG R_KM ISO8601'");
      }
      if (lat < -90.0 || lat > 90.0) throw std::invalid_argument("latitude outside [-90, 90] deg");
      if (!(r_km > 0.0)) throw std::invalid_argument("radius must be positive");
      const UtcJd t = parseIso8601(when);
      const IgrfCoefficients c = model.coefficientsAt(decimalYear(t), degree);
      const Vec3 ned = model.fieldNed(c, r_km * 1e3, lat * kDegToRad, lon * kDegToRad) * 1e9;
      std::printf("%.4f %.4f %.4f\n", ned.x(), ned.y(), ned.z());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "adcs_env field: line %d: %s\n", line_no, e.what());
      std::printf("nan nan nan\n");
      ++bad;
    }
    std::fflush(stdout);
  }
  return bad == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded("adcs_env", [&] {
    if (argc < 2) throw cli::UsageError("missing COMMAND");
    const std::string command = argv[1];
    if (command == "--help" || command == "-h") {
      std::cout << kUsage << cli::describeFlags(kFlags);
      return 0;
    }
    const cli::Args args(argc, argv, 2, kFlags);
    if (args.has("help")) {
      std::cout << kUsage << cli::describeFlags(kFlags);
      return 0;
    }
    const auto& pos = args.positionals();
    const std::size_t want = command == "field" ? 0 : 1;
    if (command != "field" && command != "sun" && command != "gmst" && command != "density") {
      throw cli::UsageError("unknown command '" + command + "'");
    }
    if (pos.size() != want) throw cli::UsageError(command + ": wrong number of arguments");
    if (args.has("degree") && command != "field") throw cli::UsageError("--degree: only for field");
    const MapParamSource config = cli::loadConfiguration(args, ADCS_CONFIG_DIR);
    const ParamReader env(config, "environment");
    if (command == "field") return runField(args, env);
    if (command == "density") {
      const double h_km = cli::parseNumber(pos[0], "ALT_KM");
      std::printf("%.6e\n", loadAtmosphere(env.sub("atmosphere")).density_kg_m3(h_km * 1e3));
      return 0;
    }
    UtcJd t;
    try {
      t = parseIso8601(pos[0]);
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("ISO8601: ") + e.what());
    }
    if (command == "gmst") {
      std::printf("%.12f\n", gmstRad(t));
      return 0;
    }
    SunParams sp;
    sp.model = SunModelKind::kEphemeris;
    sp.earth_radius_m = ParamReader(config, "orbit").positive("earth_radius_km") * 1e3;
    sp.ephemeris_knot_s = env.positive("sun_ephemeris_knot_s");
    const SunModel sun(sp, MissionClock(t));
    const Vec3 r = sun.ephemerisPosition_N(0.0);
    const Vec3 u = r.normalized();
    std::printf("%.9f %.9f %.9f %.3f\n", u.x(), u.y(), u.z(), r.norm() / 1e3);
    return 0;
  });
}
