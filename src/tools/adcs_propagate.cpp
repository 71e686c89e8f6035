// adcs_propagate: the truth dynamics alone (no sensors, no control), from given initial
// conditions with a chosen set of disturbance torques; CSV out.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/truth_dynamics.h"

namespace {

using namespace adcs;

const std::vector<cli::FlagSpec> kFlags = {
    {"inertia", true, "Ix,Iy,Iz principal inertia [kg m^2] (default: config)"},
    {"w0", true, "wx,wy,wz initial body rate [deg/s] (default: config, the report's)"},
    {"A0", true, "nine numbers, initial A_BN row-major (default: config, identity)"},
    {"duration", true, "simulated time [s] (default: one orbit period)"},
    {"dt", true, "integration step [s] (default: config control_period_s)"},
    {"torques", true, "none | all | comma list of gg,ad,mf,srp (default: config)"},
    {"out-every", true, "output interval [s] (default 1)"},
    {"out", true, "CSV file, '-' for stdout (default '-')"},
    {"config", true, "configuration directory (default: $ADCS_CONFIG_DIR or the package's)"},
    {"help", false, "print this help"},
};

void writeRow(std::FILE* f, const TruthState& s, const Vec3& H) {
  const Mat3& A = s.A_BN;
  std::fprintf(f,
               "%.3f,%.12e,%.12e,%.12e,%.15f,%.15f,%.15f,%.15f,%.15f,%.15f,%.15f,%.15f,%.15f,"
               "%.12e,%.12e,%.12e\n",
               s.t_s, s.omega_BN_B.x(), s.omega_BN_B.y(), s.omega_BN_B.z(), A(0, 0), A(0, 1),
               A(0, 2), A(1, 0), A(1, 1), A(1, 2), A(2, 0), A(2, 1), A(2, 2), H.x(), H.y(), H.z());
}

/// The configuration with the command line's overrides: inertia, initial rate and attitude,
/// torques.
struct Scenario {
  PlantConfig plant;
  Vec3 w0;
  Mat3 A0;
  TorqueSet torques;
};

Scenario scenario(const cli::Args& args) {
  const MapParamSource config = cli::loadConfiguration(args, ADCS_CONFIG_DIR);
  Scenario sc{loadPlantConfig(config), {}, {}, {}};
  PlantConfig& plant = sc.plant;
  if (args.has("inertia")) {
    const auto I = args.numbers("inertia", 3);
    Spacecraft spacecraft = plant.spacecraft;
    spacecraft.inertia_B = Vec3(I[0], I[1], I[2]).asDiagonal();
    try {
      plant.spacecraft = finalizeSpacecraft(spacecraft);
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--inertia: ") + e.what());
    }
  }
  Vec3& w0 = sc.w0;
  w0 = plant.mission.initial_omega_BN_B;
  if (args.has("w0")) {
    const auto w = args.numbers("w0", 3);
    w0 = Vec3(w[0], w[1], w[2]) * kDegToRad;
  }
  Mat3& A0 = sc.A0;
  A0 = plant.mission.initial_A_BN;
  if (args.has("A0")) {
    const auto a = args.numbers("A0", 9);
    A0 << a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8];
    if (!isRotation(A0, 1e-6))
      throw cli::UsageError("--A0: not a rotation matrix (orthonormal, det +1)");
  }
  TorqueSet& torques = sc.torques;
  torques = plant.environment.torques;
  if (args.has("torques")) {
    try {
      torques = TorqueSet::parse(args.text("torques", ""));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--torques: ") + e.what());
    }
  }
  return sc;
}

int run(const cli::Args& args) {
  const Scenario sc = scenario(args);
  const PlantConfig& plant = sc.plant;
  const Vec3& w0 = sc.w0;
  const Mat3& A0 = sc.A0;
  const TorqueSet& torques = sc.torques;
  const double dt = args.positiveNumber("dt", plant.control_period_s);
  const std::unique_ptr<Environment> env = makeEnvironment(plant);
  const double duration = args.positiveNumber("duration", env->orbit().period_s());
  const double out_every = args.positiveNumber("out-every", 1.0);
  const long steps = std::lround(duration / dt);
  const long every = std::max(1L, std::lround(out_every / dt));
  const std::string out = args.text("out", "-");

  std::FILE* f = stdout;
  if (out != "-") {
    f = std::fopen(out.c_str(), "w");
    if (f == nullptr) throw cli::UsageError("--out: cannot open '" + out + "' for writing");
  }
  TruthDynamics truth(plant.spacecraft, plant.jets, plant.wheels, *env, torques, plant.mission.seed,
                      plant.mission.physics_substeps);
  TruthState s = truth.initialState(0.0, A0, w0, plant.mission.initial_h_rw_Nms);
  const ActuatorCommand idle;
  const Vec3 H0 = truth.angularMomentum_N(s);
  std::fprintf(f, "t,wx,wy,wz,a11,a12,a13,a21,a22,a23,a31,a32,a33,Hx,Hy,Hz\n");
  writeRow(f, s, H0);
  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 1; k <= steps; ++k) {
    truth.step(s, dt, idle);
    s.t_s = k * dt;  // no accumulated round-off in the printed time
    if (k % every == 0 || k == steps) writeRow(f, s, truth.angularMomentum_N(s));
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (f != stdout) std::fclose(f);
  const Vec3 H1 = truth.angularMomentum_N(s);
  std::fprintf(stderr,
               "adcs_propagate: %.1f s simulated in %ld steps of %.3f s, torques %s; "
               "|w| %.4f -> %.4f deg/s; |H| %.6e -> %.6e N m s; %.0f sim-s per wall-s\n",
               duration, steps, dt, torques.toString().c_str(), w0.norm() * kRadToDeg,
               s.omega_BN_B.norm() * kRadToDeg, H0.norm(), H1.norm(),
               wall > 0.0 ? duration / wall : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return adcs::cli::runFlagTool(
      "adcs_propagate",
      "usage: adcs_propagate [FLAGS]\nTruth attitude dynamics alone; CSV columns "
      "t,wx,wy,wz,a11..a33,Hx,Hy,Hz (s, rad/s, A_BN row-major, ECI N m s).\n",
      argc, argv, kFlags, run);
}
