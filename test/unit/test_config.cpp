// Unit tests of the shipped configuration (config/*.yaml): every loader accepts the real
// files, a few values per file are the docs/model.md defaults converted to SI, and broken files
// give a ConfigError that names the file and line, or the key. Strict configuration: a key no
// loader reads (a typo in a file, a misspelt override) is refused naming it with the closest
// known key, and each kind of error is worded the same whether the value came from a YAML file
// (adcs_sim) or from the parameter server (the node graph).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/shared_config.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/core/plant/plant_config.h"

namespace adcs {
namespace {

namespace fs = std::filesystem;

// Unit conversions, by hand: 1 deg = pi/180 rad; 1 deg/sqrt(h) = (pi/180)/60 rad/sqrt(s);
// 1 deg/h/sqrt(h) = (pi/180)/(3600*60) rad/s/sqrt(s); 1 deg/h = (pi/180)/3600 rad/s.
constexpr double kDeg = kPi / 180.0;

MapParamSource shippedConfig() { return loadConfigDirectory(ADCS_CONFIG_DIR); }

// Both loaders, in the order the tools call them.
void loadAll(const MapParamSource& source) {
  loadPlantConfig(source);
  loadOnboardConfig(source);
}

// The ConfigError message of f(), or "" (with a test failure) when f() does not throw one.
std::string configErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

// A scratch copy of config/ (with data/) that a test may edit; removed with the object.
class ScratchConfig {
 public:
  explicit ScratchConfig(const std::string& name)
      : dir_(fs::path(::testing::TempDir()) / ("adcs_test_config_" + name)) {
    fs::remove_all(dir_);
    fs::copy(ADCS_CONFIG_DIR, dir_, fs::copy_options::recursive);
  }
  ~ScratchConfig() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  ScratchConfig(const ScratchConfig&) = delete;
  ScratchConfig& operator=(const ScratchConfig&) = delete;
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

std::vector<std::string> readLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Replace the one line of `path` that starts with `prefix` by `to` ("" deletes it); returns
// its 1-based line number, 0 when no line or more than one line matched.
int replaceLine(const fs::path& path, const std::string& prefix, const std::string& to) {
  std::vector<std::string> lines = readLines(path);
  int found = 0;
  int count = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].compare(0, prefix.size(), prefix) == 0) {
      found = static_cast<int>(i) + 1;
      ++count;
    }
  }
  if (count != 1) return 0;
  std::ofstream out(path);
  for (int i = 0; i < static_cast<int>(lines.size()); ++i) {
    if (i + 1 != found) {
      out << lines[i] << '\n';
    } else if (!to.empty()) {
      out << to << '\n';
    }
  }
  return found;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// A directory's configuration checked as the tools check it (tools/cli.cpp loadConfiguration):
// both loaders, then no leaf that neither read.
void loadChecked(const fs::path& dir) {
  const MapParamSource config = loadConfigDirectory(dir.string());
  loadAll(config);
  requireKnownKeys(config);
}

// The ConfigError of loading and checking `dir` with `overrides` as its last file.
std::string errorWithOverrides(const std::string& name, const std::string& overrides) {
  const ScratchConfig scratch(name);
  writeFile(scratch.dir() / "zz_overrides.yaml", overrides);
  return configErrorOf([&] { loadChecked(scratch.dir()); });
}

// ---------------------------------------------------------------- the shipped files

TEST(ShippedConfig, EveryLoaderAcceptsIt) {
  const MapParamSource config = shippedConfig();
  const PlantConfig plant = loadPlantConfig(config);
  const OnboardConfig flight = loadOnboardConfig(config);
  // makeEnvironment reads the IGRF file; the simulation cross-checks plant and flight
  // (gyro rate a whole multiple of the tick rate, inertia shared by every component).
  EXPECT_NO_THROW(makeEnvironment(plant));
  for (ActuatorConfig actuators : {ActuatorConfig::kJets, ActuatorConfig::kWheelsAndJets}) {
    EXPECT_NO_THROW(MissionSimulation(plant, flight, actuators)) << toString(actuators);
  }
}

TEST(ShippedConfig, MissionAndOrbitAreTheDecisionsDefaults) {
  const PlantConfig c = loadPlantConfig(shippedConfig());
  // docs/model.md "Epoch, time, Earth rotation, Sun": t0 = 2024-09-22T12:44:00Z.
  EXPECT_EQ(c.epoch_utc, "2024-09-22T12:44:00");
  // docs/model.md "Actuators": one control tick of 0.1 s.
  EXPECT_DOUBLE_EQ(c.control_period_s, 0.1);
  // docs/model.md "Control": w0 = [12, -9, -11] deg/s, A_BN(0) = identity.
  EXPECT_LE((c.mission.initial_omega_BN_B - Vec3(12.0, -9.0, -11.0) * kDeg).norm(), 1e-15);
  EXPECT_EQ(c.mission.initial_A_BN, Mat3::Identity());
  // docs/model.md "Orbit": R = 6378.137 km, mu = 398600.4418 km^3/s^2, r_p, r_a = R + 400, 600
  // km, i = 6 deg, RAAN = argp = theta0 = 0.
  EXPECT_DOUBLE_EQ(c.orbit.earth_radius_m, 6378137.0);
  EXPECT_DOUBLE_EQ(c.orbit.mu_m3_s2, 398600.4418e9);
  EXPECT_DOUBLE_EQ(c.orbit.pericenter_altitude_m, 400e3);
  EXPECT_DOUBLE_EQ(c.orbit.apocenter_altitude_m, 600e3);
  EXPECT_NEAR(c.orbit.inclination_rad, 6.0 * kDeg, 1e-15);
  EXPECT_EQ(c.orbit.raan_rad, 0.0);
  EXPECT_EQ(c.orbit.arg_perigee_rad, 0.0);
  EXPECT_EQ(c.orbit.true_anomaly0_rad, 0.0);
  // docs/model.md "Orbit": a = 6878.137 km, e = 0.0145388, period 5676.98 s.
  const KeplerOrbit orbit(c.orbit);
  EXPECT_NEAR(orbit.semiMajorAxis_m(), 6878137.0, 1e-6);
  EXPECT_NEAR(orbit.eccentricity(), 0.0145388, 1e-7);
  EXPECT_NEAR(orbit.period_s(), 5676.98, 0.01);
}

TEST(ShippedConfig, EnvironmentIsTheDecisionsDefaults) {
  const PlantConfig c = loadPlantConfig(shippedConfig());
  const EnvironmentParams& e = c.environment;
  // docs/model.md "Epoch, time, Earth rotation, Sun": ephemeris Sun, cylindrical shadow of
  // radius R (the orbit's Earth radius, not a second copy).
  EXPECT_EQ(e.sun.model, SunModelKind::kEphemeris);
  EXPECT_EQ(e.sun.eclipse, EclipseModelKind::kCylindrical);
  EXPECT_EQ(e.sun.earth_radius_m, c.orbit.earth_radius_m);
  // docs/model.md "Perturbation torques": w_E = 2 pi / 86164.1 s, gusts up to 300 km/h redrawn
  // every 10 s, IGRF degree 13 at reference radius 6371.2 km, all four torques on.
  EXPECT_NEAR(e.earth_rotation_rate_rad_s, 2.0 * kPi / 86164.1, 1e-18);
  EXPECT_NEAR(e.gust_max_speed_m_s, 300.0 / 3.6, 1e-12);
  EXPECT_DOUBLE_EQ(e.gust_period_s, 10.0);
  EXPECT_EQ(e.igrf_degree, 13);
  EXPECT_DOUBLE_EQ(e.igrf_reference_radius_m, 6371200.0);
  EXPECT_TRUE(e.torques.gravity_gradient && e.torques.drag && e.torques.magnetic && e.torques.srp);
  EXPECT_TRUE(contains(e.igrf_file, "igrf14coeffs.txt")) << e.igrf_file;
  // Report table 9 (eq. 18): 400 km row, rho = 3.725e-3 kg/km^3 = 3.725e-12 kg/m^3.
  EXPECT_NEAR(c.atmosphere->density_kg_m3(400e3), 3.725e-12, 1e-24);
}

TEST(ShippedConfig, SpacecraftAndActuatorsAreTheDecisionsDefaults) {
  const PlantConfig c = loadPlantConfig(shippedConfig());
  // docs/model.md "Spacecraft": M = 8 kg, I = diag(1/30, 1/15, 13/150) kg m^2, CoM at
  // [0.015, 0.015, 0.015] m, cd = 2.10, dipole [0.0015, 0.0077, 0.0015] A m^2 with a
  // Gauss-Markov term of sigma 1e-4 A m^2 and tau 100 s, 8 surfaces (table 3).
  EXPECT_DOUBLE_EQ(c.spacecraft.mass_kg, 8.0);
  const Mat3 inertia = Vec3(1.0 / 30.0, 1.0 / 15.0, 13.0 / 150.0).asDiagonal();
  EXPECT_LE((c.spacecraft.inertia_B - inertia).cwiseAbs().maxCoeff(), 1e-17);
  EXPECT_LE((c.spacecraft.com_G - Vec3::Constant(0.015)).norm(), 1e-17);
  EXPECT_DOUBLE_EQ(c.spacecraft.drag_coefficient, 2.10);
  EXPECT_LE((c.spacecraft.residual_dipole_B - Vec3(0.0015, 0.0077, 0.0015)).norm(), 1e-17);
  EXPECT_DOUBLE_EQ(c.spacecraft.dipole_noise_sigma_Am2, 1e-4);
  EXPECT_DOUBLE_EQ(c.spacecraft.dipole_noise_tau_s, 100.0);
  EXPECT_EQ(c.spacecraft.surfaces.size(), 8u);
  // docs/model.md "Actuators": F = 5 mN, Isp = 150 s, minimum impulse bit 1.7e-4 N s; flow
  // per open jet F / (Isp g0) = 0.005 / (150 * 9.80665) = 3.399054e-6 kg/s (hand computed).
  EXPECT_DOUBLE_EQ(c.jets.thrust_N, 0.005);
  EXPECT_DOUBLE_EQ(c.jets.isp_s, 150.0);
  EXPECT_DOUBLE_EQ(c.jets.min_impulse_bit_Ns, 1.7e-4);
  EXPECT_NEAR(c.jets.massFlowPerJet_kg_s(), 3.399054e-6, 1e-12);
  // docs/model.md "Actuators": wheel limits 3.2 mN m and 0.020 N m s; report 6.2 pyramid, first
  // column of A_RW = [-1, -1, 1] / sqrt(3).
  EXPECT_DOUBLE_EQ(c.wheels.max_torque_Nm, 3.2e-3);
  EXPECT_DOUBLE_EQ(c.wheels.max_momentum_Nms, 0.020);
  EXPECT_LE((c.wheels.A_rw.col(0) - Vec3(-1.0, -1.0, 1.0) / std::sqrt(3.0)).norm(), 1e-15);
}

TEST(ShippedConfig, SensorsAndEstimatorAreTheDecisionsDefaults) {
  const MapParamSource config = shippedConfig();
  const OnboardConfig f = loadOnboardConfig(config);
  // docs/model.md "Sensors": gyro at 10 Hz, ARW 0.15 deg/sqrt(h), RRW 0.3 deg/h/sqrt(h),
  // b(0) = [1, 1, 1] deg/h (conversions at the top of the file).
  EXPECT_DOUBLE_EQ(f.gyro.sample_rate_hz, 10.0);
  EXPECT_NEAR(f.gyro.arw_rad_sqrt_s, 0.15 * kDeg / 60.0, 1e-18);
  EXPECT_NEAR(f.gyro.rrw_rad_s_sqrt_s, 0.3 * kDeg / (3600.0 * 60.0), 1e-20);
  EXPECT_LE((f.gyro.initial_bias_rad_s - Vec3::Constant(kDeg / 3600.0)).norm(), 1e-20);
  // docs/model.md "Sensors": star tracker at 10 Hz, FOV half-angle 10 deg, sigma 0.0027778 deg,
  // Sun exclusion 10 deg, Earth-limb exclusion off; docs/model.md "Frames": boresight body -y.
  const StarTrackerParams& st = f.star_tracker;
  EXPECT_DOUBLE_EQ(st.rate_hz, 10.0);
  EXPECT_NEAR(st.fov_half_angle_rad, 10.0 * kDeg, 1e-15);
  EXPECT_NEAR(st.sigma_rad, 0.0027778 * kDeg, 1e-18);
  EXPECT_NEAR(st.sun_exclusion_half_angle_rad, 10.0 * kDeg, 1e-15);
  EXPECT_FALSE(st.earth_limb_exclusion);
  EXPECT_LE((st.A_BS.col(0) - Vec3(0.0, -1.0, 0.0)).norm(), 1e-15);
  // The limb test uses the orbit's Earth radius (docs/model.md "Orbit": 6378.137 km).
  EXPECT_EQ(st.earth_radius_m, loadOrbitParams(ParamReader(config, "orbit")).earth_radius_m);
  EXPECT_DOUBLE_EQ(st.earth_radius_m, 6378137.0);
  // docs/model.md "Attitude determination": k_a = 0.05, k_b = 0.005; Wahba w_i = 1/3.
  EXPECT_DOUBLE_EQ(f.estimator.k_a_1_s, 0.05);
  EXPECT_DOUBLE_EQ(f.estimator.k_b_Nm_rad, 0.005);
  for (double w : f.estimator.wahba_weights) EXPECT_NEAR(w, 1.0 / 3.0, 1e-15);
}

TEST(ShippedConfig, ControlModesAndAllocationAreTheDecisionsDefaults) {
  const OnboardConfig f = loadOnboardConfig(shippedConfig());
  const DetumbleParams& d = f.control.detumble;
  // docs/model.md "Control": k_w1 = 0.8 [1, 1/4, 1/16] N m s, off below 0.02 rad/s;
  // k_w2 = 0.6 [1/2, 1/2, 1] N m s, off below 0.0007 rad/s.
  EXPECT_LE((d.k_w1_Nms - 0.8 * Vec3(1.0, 0.25, 0.0625)).norm(), 1e-16);
  EXPECT_DOUBLE_EQ(d.coarse_cutoff_rad_s, 0.02);
  EXPECT_LE((d.k_w2_Nms - 0.6 * Vec3(0.5, 0.5, 1.0)).norm(), 1e-16);
  EXPECT_DOUBLE_EQ(d.fine_cutoff_rad_s, 0.0007);
  // Report section 9.3 (docs/model.md "Control": the report's gains and bounds): jets kp 0.016,
  // kd 0.072, |T| <= 1e-2; wheels kp 0.0016, kd 0.0072, |T| <= 1e-3; dead zone 1e-6 N m.
  const PointingParams& p = f.control.pointing;
  EXPECT_DOUBLE_EQ(p.jets.kp_Nm, 0.016);
  EXPECT_DOUBLE_EQ(p.jets.kd_Nms, 0.072);
  EXPECT_DOUBLE_EQ(p.jets.max_torque_Nm, 1e-2);
  EXPECT_DOUBLE_EQ(p.wheels.kp_Nm, 0.0016);
  EXPECT_DOUBLE_EQ(p.wheels.kd_Nms, 0.0072);
  EXPECT_DOUBLE_EQ(p.wheels.max_torque_Nm, 1e-3);
  EXPECT_DOUBLE_EQ(p.dead_zone_Nm, 1e-6);
  // docs/model.md "Control": phases of 2500 s and 60 s; slew done below 2 deg held 20 s.
  EXPECT_DOUBLE_EQ(f.modes.detumble_coarse_duration_s, 2500.0);
  EXPECT_DOUBLE_EQ(f.modes.detumble_fine_duration_s, 60.0);
  EXPECT_NEAR(f.modes.slew_done_rad, 2.0 * kDeg, 1e-16);
  EXPECT_DOUBLE_EQ(f.modes.slew_settle_s, 20.0);
  // docs/model.md "Actuators": desaturate at each pericenter, or above 80 % of h_max, until
  // the momentum is removed (1200 s at most: 0.016 N m s in one wheel takes 677 s with the
  // jets' +-1.53e-5 N m of pure x torque, test_allocation), with tau_d = 5 s.
  EXPECT_DOUBLE_EQ(f.modes.desaturation_max_duration_s, 1200.0);
  EXPECT_DOUBLE_EQ(f.modes.desaturation_momentum_fraction, 0.8);
  EXPECT_DOUBLE_EQ(f.allocation.desaturation_tau_s, 5.0);
}

// ---------------------------------------------------------------- broken files

TEST(BrokenConfig, YamlSyntaxErrorNamesTheFileAndLine) {
  const ScratchConfig scratch("syntax");
  const fs::path& dir = scratch.dir();
  const fs::path file = dir / "control.yaml";
  const int line = replaceLine(file, "    slew_done_deg:", "    slew_done_deg: 2.0: 3.0");
  ASSERT_GT(line, 0) << "control.yaml no longer has the edited line";
  const std::string what = configErrorOf([&] { loadConfigDirectory(dir.string()); });
  EXPECT_TRUE(contains(what, file.string())) << what;
  EXPECT_TRUE(contains(what, "line " + std::to_string(line) + ",")) << what;
}

TEST(BrokenConfig, StringWhereANumberBelongsNamesTheKey) {
  const ScratchConfig scratch("type");
  const fs::path& dir = scratch.dir();
  ASSERT_GT(replaceLine(dir / "estimator.yaml", "  k_a_1_s:", "  k_a_1_s: fast"), 0);
  const MapParamSource config = loadConfigDirectory(dir.string());  // valid YAML
  const std::string what = configErrorOf([&] { loadOnboardConfig(config); });
  EXPECT_TRUE(contains(what, "estimator/k_a_1_s")) << what;
  EXPECT_TRUE(contains(what, "number")) << what;
}

TEST(BrokenConfig, KeyMissingFromAFileIsNamed) {
  const ScratchConfig scratch("missing_key");
  const fs::path& dir = scratch.dir();
  ASSERT_GT(replaceLine(dir / "orbit.yaml", "  mu_km3_s2:", ""), 0);
  const MapParamSource config = loadConfigDirectory(dir.string());
  const std::string what = configErrorOf([&] { loadPlantConfig(config); });
  EXPECT_TRUE(contains(what, "orbit/mu_km3_s2")) << what;
  EXPECT_TRUE(contains(what, "missing")) << what;
}

TEST(BrokenConfig, MissingFilesAreNamed) {
  const ScratchConfig scratch("missing_file");
  const fs::path& dir = scratch.dir();
  // The IGRF coefficients file the environment names.
  fs::remove(dir / "data" / "igrf14coeffs.txt");
  const MapParamSource without_igrf = loadConfigDirectory(dir.string());
  const std::string igrf = configErrorOf([&] { loadPlantConfig(without_igrf); });
  EXPECT_TRUE(contains(igrf, "environment/igrf_file")) << igrf;
  EXPECT_TRUE(contains(igrf, "igrf14coeffs.txt")) << igrf;
  // A whole configuration file: its first key read is reported.
  fs::remove(dir / "allocation.yaml");
  const MapParamSource without_allocation = loadConfigDirectory(dir.string());
  const std::string alloc = configErrorOf([&] { loadOnboardConfig(without_allocation); });
  EXPECT_TRUE(contains(alloc, "allocation/desaturation_tau_s")) << alloc;
  // A directory with no configuration at all.
  const std::string none = configErrorOf([&] { loadConfigDirectory((dir / "data").string()); });
  EXPECT_TRUE(contains(none, (dir / "data").string())) << none;
}

// Required keys across every file: removing any one makes the loaders fail naming it.
TEST(BrokenConfig, EveryRequiredKeyIsNamedWhenMissing) {
  const std::vector<std::string> required = {
      "mission/epoch_utc",
      "mission/control_period_s",
      "mission/initial_rate_deg_s",
      "orbit/earth_radius_km",
      "orbit/inclination_deg",
      "environment/igrf_file",
      "environment/igrf_degree",
      "environment/atmosphere/density_kg_km3",
      "spacecraft/mass_kg",
      "spacecraft/inertia_kgm2",
      "spacecraft/surfaces/z_plus/area_m2",
      "actuators/jets/thrust_n",
      "actuators/jets/jet_2/inclination_deg",
      "actuators/wheels/max_momentum_nms",
      "sensors/gyro/arw_deg_sqrt_h",
      "sensors/star_tracker/accuracy_deg",
      "estimator/k_b_nm_rad",
      "control/detumble/coarse_gain_nms",
      "control/pointing/jets/kp_nm",
      "control/pointing/wheels/max_torque_nm",
      "control/modes/slew_done_deg",
      "control/modes/desaturation_max_duration_s",
      "allocation/desaturation_tau_s",
  };
  const MapParamSource shipped = shippedConfig();
  ASSERT_NO_THROW(loadAll(shipped));
  for (const std::string& key : required) {
    ASSERT_EQ(shipped.values().count(key), 1u) << key << " is not a leaf of the shipped config";
    MapParamSource config = shipped;
    config.erase(key);
    const std::string what = configErrorOf([&] { loadAll(config); });
    EXPECT_TRUE(contains(what, key + ": missing")) << "removed " << key << ", got: " << what;
  }
}

// ---------------------------------------------------------------- unknown keys

TEST(UnknownKeys, EveryShippedKeyIsOneALoaderReads) {
  const MapParamSource config = shippedConfig();
  loadAll(config);
  EXPECT_NO_THROW(requireKnownKeys(config));
}

TEST(UnknownKeys, AKeyNoLoaderReadsIsNamedWithTheClosestKnownKey) {
  const MapParamSource config = shippedConfig();
  loadAll(config);
  MapParamSource typo = config;  // a copy keeps the keys the loaders read
  typo.set("spacecraft/mass_kgg", 8.4);
  EXPECT_EQ(configErrorOf([&] { requireKnownKeys(typo); }),
            "spacecraft/mass_kgg: unknown key (did you mean spacecraft/mass_kg?)");
  // Nothing read yet: every leaf is unknown, listed up to ten with a count of the rest.
  const std::string none = configErrorOf([&] { requireKnownKeys(shippedConfig()); });
  EXPECT_TRUE(contains(none, "actuators/jets/isp_s: unknown key;")) << none;
  EXPECT_TRUE(contains(none, "more unknown keys")) << none;
}

TEST(UnknownKeys, ViewsRecordIntoTheirConfigurationAndCopiesApart) {
  MapParamSource config;
  config.set("a/b", 1.0);
  config.set("plant/a/c", 2.0);
  {
    const MapParamSource plant = sideView(config, ConfigSide::kPlant);
    EXPECT_EQ(ParamReader(plant, "a").number("c"), 2.0);
  }
  EXPECT_EQ(config.knownKeys(), (std::set<std::string>{"a/c", "plant/a/c"}));
  MapParamSource copy = config;
  EXPECT_EQ(ParamReader(copy, "a").number("b"), 1.0);
  EXPECT_EQ(copy.knownKeys().count("a/b"), 1u);
  EXPECT_EQ(config.knownKeys().count("a/b"), 0u);
  EXPECT_EQ(configErrorOf([&] { requireKnownKeys(config); }),
            "a/b: unknown key (did you mean a/c?)");
  EXPECT_NO_THROW(requireKnownKeys(copy));
}

TEST(UnknownKeys, ATypoInAFileStopsTheLoad) {
  const ScratchConfig scratch("unknown_in_file");
  ASSERT_GT(replaceLine(scratch.dir() / "spacecraft.yaml",
                        "  mass_kg:", "  mass_kg: 8.0\n  drag_coefficent: 2.2"),
            0);
  EXPECT_EQ(configErrorOf([&] { loadChecked(scratch.dir()); }),
            "spacecraft/drag_coefficent: unknown key (did you mean spacecraft/drag_coefficient?)");
}

TEST(UnknownKeys, AMisspeltOverrideIsNamedAsWritten) {
  // Before the check the truth ran with 8 kg and said nothing.
  const ScratchConfig scratch("misspelt_override");
  writeFile(scratch.dir() / "zz_overrides.yaml", "plant: {spacecraft: {mass_kgg: 8.4}}\n");
  const MapParamSource config = loadConfigDirectory(scratch.dir().string());
  EXPECT_DOUBLE_EQ(loadPlantConfig(config).spacecraft.mass_kg, 8.0);
  EXPECT_EQ(configErrorOf([&] { loadChecked(scratch.dir()); }),
            "plant/spacecraft/mass_kgg: unknown key (did you mean plant/spacecraft/mass_kg?)");
  EXPECT_EQ(errorWithOverrides("misspelt_onboard", "onboard: {estimator: {k_a_1s: 0.1}}\n"),
            "onboard/estimator/k_a_1s: unknown key (did you mean onboard/estimator/k_a_1_s?)");
  EXPECT_EQ(errorWithOverrides("misspelt_top", "plnt: {spacecraft: {mass_kg: 8.4}}\n"),
            "plnt/spacecraft/mass_kg: unknown key (did you mean plant/spacecraft/mass_kg?)");
}

TEST(UnknownKeys, AnOverrideIsKnownOnlyWhereItsSideReadsTheKey) {
  // The truth never reads the flight software's tuning, nor the flight software the run seed.
  EXPECT_TRUE(contains(errorWithOverrides("plant_control",
                                          "plant: {control: {modes: "
                                          "{slew_done_deg: 3.0}}}\n"),
                       "plant/control/modes/slew_done_deg: unknown key"));
  EXPECT_TRUE(contains(errorWithOverrides("onboard_seed", "onboard: {mission: {seed: 3}}\n"),
                       "onboard/mission/seed: unknown key"));
  // What each side reads may be overridden on that side, nominal keys anywhere.
  const ScratchConfig scratch("good_overrides");
  writeFile(scratch.dir() / "zz_overrides.yaml",
            "plant: {spacecraft: {mass_kg: 8.4}, mission: {seed: 3}}\n"
            "onboard: {estimator: {k_a_1_s: 0.1}, spacecraft: {mass_kg: 8.2}}\n"
            "control: {modes: {slew_done_deg: 3.0}}\n");
  EXPECT_NO_THROW(loadChecked(scratch.dir()));
}

TEST(UnknownKeys, AnOptionalKeyIsKnownWhenAbsent) {
  // environment/atmosphere/density_scale is asked for (has) and defaults to 1 when absent.
  const std::string optional = "plant: {environment: {atmosphere: {density_scale: 1.2}}}\n";
  const ScratchConfig scratch("optional");
  writeFile(scratch.dir() / "zz_overrides.yaml", optional);
  EXPECT_NO_THROW(loadChecked(scratch.dir()));
  EXPECT_EQ(errorWithOverrides("optional_typo",
                               "plant: {environment: {atmosphere: {density_scal: 1.2}}}\n"),
            "plant/environment/atmosphere/density_scal: unknown key (did you mean "
            "plant/environment/atmosphere/density_scale?)");
}

TEST(UnknownKeys, EveryUnknownKeyIsListedAndSubtreesLimitTheCheck) {
  MapParamSource config = shippedConfig();
  config.set("onboard/control/modes/slew_done_dg", 3.0);
  config.set("spacecraft/mas_kg", 8.0);
  loadAll(config);
  EXPECT_EQ(configErrorOf([&] { requireKnownKeys(config); }),
            "onboard/control/modes/slew_done_dg: unknown key (did you mean "
            "onboard/control/modes/slew_done_deg?); spacecraft/mas_kg: unknown key (did you mean "
            "spacecraft/mass_kg?)");
  // A flight-software node checks what only the flight software reads.
  EXPECT_EQ(configErrorOf([&] {
              requireKnownKeys(config, {"onboard", "control"});
            }),
            "onboard/control/modes/slew_done_dg: unknown key (did you mean "
            "onboard/control/modes/slew_done_deg?)");
  EXPECT_NO_THROW(requireKnownKeys(config, {"plant", "estimator"}));
}

// ---------------------------------------------------------------- one wording per error

// The ConfigError of loading the shipped configuration with `file_text` as an overrides file
// (adcs_sim's way) and with the leaf `key` set to `graph_value` in memory (what the parameter
// server gives the nodes); both must be `expected`.
void expectSameWording(const std::string& name, const std::string& file_text,
                       const std::string& key, const MapParamSource::Value& graph_value,
                       const std::string& expected) {
  EXPECT_EQ(errorWithOverrides(name, file_text), expected) << file_text;
  MapParamSource graph = shippedConfig();
  graph.set(key, graph_value);
  EXPECT_EQ(configErrorOf([&] {
              loadAll(graph);
              requireKnownKeys(graph);
            }),
            expected)
      << key;
}

TEST(Wording, EachKindOfErrorReadsTheSameFromAFileAndFromTheParameterServer) {
  const double nan = std::nan("");
  // YAML's NaN (.nan) is a number that is not finite, as rosparam reads it.
  expectSameWording("nan", "plant: {spacecraft: {mass_kg: .nan}}\n", "plant/spacecraft/mass_kg",
                    nan, "plant/spacecraft/mass_kg: must be a finite number");
  expectSameWording("inf_list", "spacecraft: {com_m: [-.inf, 0.0, 0.0]}\n", "spacecraft/com_m",
                    std::vector<double>{-HUGE_VAL, 0.0, 0.0},
                    "spacecraft/com_m: all elements must be finite numbers");
  expectSameWording("type", "spacecraft: {mass_kg: heavy}\n", "spacecraft/mass_kg",
                    std::string("heavy"), "spacecraft/mass_kg: must be a number, got 'heavy'");
  expectSameWording("type_bool", "mission: {seed: yes}\n", "mission/seed", true,
                    "mission/seed: must be a number, got true");
  expectSameWording("range", "spacecraft: {mass_kg: -8.0}\n", "spacecraft/mass_kg", -8.0,
                    "spacecraft/mass_kg: must be positive, got -8");
  expectSameWording("unknown", "plant: {spacecraft: {mass_kgg: 8.4}}\n",
                    "plant/spacecraft/mass_kgg", 8.4,
                    "plant/spacecraft/mass_kgg: unknown key (did you mean "
                    "plant/spacecraft/mass_kg?)");
  // Missing: the first key a loader reads and does not find.
  const ScratchConfig scratch("missing_wording");
  ASSERT_GT(replaceLine(scratch.dir() / "spacecraft.yaml", "  mass_kg:", ""), 0);
  MapParamSource graph = shippedConfig();
  graph.erase("spacecraft/mass_kg");
  const std::string expected = "spacecraft/mass_kg: missing (expected a number)";
  EXPECT_EQ(configErrorOf([&] { loadChecked(scratch.dir()); }), expected);
  EXPECT_EQ(configErrorOf([&] { loadAll(graph); }), expected);
}

TEST(Wording, BadListsAndDatesReadTheSameFromBothReaders) {
  // RosParamSource builds lists and refuses dates with the same two functions.
  EXPECT_EQ(configErrorOf([&] {
              makeList("k", {1.0, std::string("a")});
            }),
            "k: a list must hold only numbers or only strings");
  EXPECT_EQ(configErrorOf([&] {
              makeList("k", {1.0, std::nullopt});
            }),
            "k: a list must hold only numbers or only strings");
  EXPECT_EQ(configErrorOf([&] { makeList("k", {true}); }),
            "k: a list must hold only numbers or only strings");
  EXPECT_EQ(errorWithOverrides("mixed_list", "spacecraft: {com_m: [0.0, a, 0.0]}\n"),
            "spacecraft/com_m: a list must hold only numbers or only strings");
  EXPECT_EQ(errorWithOverrides("nested_list", "spacecraft: {com_m: [[0.0], 0.0, 0.0]}\n"),
            "spacecraft/com_m: a list must hold only numbers or only strings");
  EXPECT_EQ(errorWithOverrides("date", "mission: {epoch_utc: 2024-09-22T12:44:00}\n"),
            "mission/epoch_utc: a date or time is not a configuration value (quote it to make it "
            "a string)");
}

// ---------------------------------------------------------------- YAML 1.1 scalars

// The value `text` has as the YAML value of a leaf (adcs_sim's reader).
MapParamSource::Value yamlValue(const std::string& text) {
  const fs::path path = fs::path(::testing::TempDir()) / "adcs_test_config_scalar.yaml";
  writeFile(path, "k: " + text + "\n");
  MapParamSource out;
  loadYamlFile(path.string(), out);
  fs::remove(path);
  return out.values().at("k");
}

// Each as PyYAML's SafeLoader (rosparam, roslaunch) types it: python3 -c "import yaml;
// print(repr(yaml.safe_load('k: 1e-3')['k']))" gives '1e-3', for 0x10 gives 16, and so on.
TEST(YamlScalars, PlainScalarsAreTypedAsRosparamTypesThem) {
  using V = MapParamSource::Value;
  EXPECT_EQ(yamlValue("1.0e-3"), V(1.0e-3));
  EXPECT_EQ(yamlValue("1.5"), V(1.5));
  EXPECT_EQ(yamlValue("-2"), V(-2.0));
  EXPECT_EQ(yamlValue("1_000"), V(1000.0));
  EXPECT_EQ(yamlValue("0x10"), V(16.0));
  EXPECT_EQ(yamlValue("017"), V(15.0));
  EXPECT_EQ(yamlValue("0b101"), V(5.0));
  EXPECT_EQ(yamlValue("1:30"), V(90.0));
  EXPECT_EQ(yamlValue(".inf"), V(HUGE_VAL));
  EXPECT_EQ(yamlValue("-.Inf"), V(-HUGE_VAL));
  EXPECT_TRUE(std::isnan(std::get<double>(yamlValue(".nan"))));
  EXPECT_TRUE(std::isnan(std::get<double>(yamlValue(".NaN"))));
  EXPECT_EQ(yamlValue("yes"), V(true));
  EXPECT_EQ(yamlValue("Off"), V(false));
  EXPECT_EQ(yamlValue("true"), V(true));
  // Strings: YAML 1.1 floats need a '.' and a signed exponent; "nan" and quoted text stay text.
  EXPECT_EQ(yamlValue("1e-3"), V(std::string("1e-3")));
  EXPECT_EQ(yamlValue("1.0e3"), V(std::string("1.0e3")));
  EXPECT_EQ(yamlValue("nan"), V(std::string("nan")));
  EXPECT_EQ(yamlValue("\"8.4\""), V(std::string("8.4")));
  EXPECT_EQ(yamlValue("'yes'"), V(std::string("yes")));
  EXPECT_EQ(yamlValue("!!str 5"), V(std::string("5")));
  EXPECT_EQ(yamlValue("!!float 5"), V(5.0));
  EXPECT_EQ(yamlValue("[1, 2.5]"), V(std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(yamlValue("[a, b]"), V(std::vector<std::string>{"a", "b"}));
  // The exponent form that is text says why where a number belongs.
  const std::string exponent = errorWithOverrides("exponent", "spacecraft: {mass_kg: 8e0}\n");
  EXPECT_TRUE(contains(exponent, "spacecraft/mass_kg: must be a number, got '8e0' (YAML 1.1"))
      << exponent;
}

// ---- one bound per parameter (param_table.h)

// Values just outside a field's bounds, in the key's unit: the bound itself when it is open,
// one below / above it otherwise, half-way between two integers for a whole number.
std::vector<double> outside(const Bounds& b) {
  std::vector<double> v;
  if (std::isfinite(b.lo)) v.push_back(b.lo_open ? b.lo : b.lo - 1.0);
  if (std::isfinite(b.hi)) v.push_back(b.hi_open ? b.hi : b.hi + 1.0);
  if (b.whole && std::isfinite(b.lo)) v.push_back(b.lo + 0.5);
  return v;
}

// check(bad) throws std::invalid_argument naming `member` ("Type.member").
template <class S>
void expectRejected(const std::function<void(const S&)>& check, const S& bad,
                    const std::string& key, double v, const std::string& member) {
  try {
    check(bad);
    ADD_FAILURE() << key << " = " << v << ": validate accepted it";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(member), std::string::npos) << e.what();
  }
}

// For every field of `table` with a key: the shipped configuration loads; each value outside
// the field's bounds makes the loader throw "<prefix>/<key>: <violation>" and validate() of
// the loaded struct with that value (converted to the member's unit) throw naming the member.
template <class S>
void expectOneBoundPerField(const ParamTable<S>& table, const std::string& prefix,
                            const std::function<S(const MapParamSource&)>& load,
                            const std::function<void(const S&)>& check) {
  const S good = load(shippedConfig());
  EXPECT_NO_THROW(check(good)) << table.type;
  for (const Field<S>& f : table.fields) {
    if (f.key == nullptr) continue;
    const std::string key = prefix + "/" + f.key;
    for (double v : outside(f.bounds)) {
      MapParamSource source = shippedConfig();
      source.set(key, v);
      EXPECT_EQ(configErrorOf([&] { load(source); }), key + ": " + f.bounds.violation(v));
      S bad = good;
      if (f.real != nullptr) {
        bad.*(f.real) = f.unit.to_si(v);
      } else if (v == std::floor(v) && std::abs(v) <= std::numeric_limits<int>::max()) {
        bad.*(f.whole) = static_cast<int>(v);
      } else {
        continue;  // an int member cannot hold it
      }
      expectRejected(check, bad, key, v, std::string(table.type) + "." + f.member);
    }
  }
  for (const Vec3Field<S>& f : table.vectors) {
    if (f.key == nullptr) continue;
    const std::string key = prefix + "/" + f.key;
    for (double v : outside(f.bounds)) {
      MapParamSource source = shippedConfig();
      source.set(key, std::vector<double>{v, v, v});
      EXPECT_EQ(configErrorOf([&] { load(source); }),
                key + ": every element " + f.bounds.violation(v));
      S bad = good;
      bad.*(f.vec) = Vec3::Constant(f.unit.to_si(v));
      expectRejected(check, bad, key, v, std::string(table.type) + "." + f.member);
    }
  }
}

TEST(ParamTable, LoaderAndValidateShareEveryBound) {
  expectOneBoundPerField<FaultDetectionParams>(
      faultDetectionTable(), "allocation/fault_detection",
      [](const MapParamSource& s) { return loadOnboardConfig(s).fault_detection; },
      [](const FaultDetectionParams& p) { validate(p); });
  expectOneBoundPerField<AllocationParams>(
      allocationParamTable(), "allocation",
      [](const MapParamSource& s) { return loadOnboardConfig(s).allocation; },
      [](const AllocationParams& p) { validate(p); });
  expectOneBoundPerField<MekfParams>(
      mekfParamTable(), "estimator/mekf",
      [](const MapParamSource& s) { return loadOnboardConfig(s).estimator.mekf; },
      [](const MekfParams& p) { validate(p); });
  expectOneBoundPerField<EstimatorParams>(
      estimatorParamTable(), "estimator",
      [](const MapParamSource& s) { return loadOnboardConfig(s).estimator; },
      [](const EstimatorParams& p) { validate(p); });
  expectOneBoundPerField<GyroParams>(
      gyroParamTable(), std::string("sensors") + "/gyro",  // config keys, not the topics
      [](const MapParamSource& s) { return loadPlantConfig(s).gyro; },
      [](const GyroParams& p) { validate(p); });
  expectOneBoundPerField<StarTrackerParams>(
      starTrackerParamTable(), std::string("sensors") + "/star_tracker",
      [](const MapParamSource& s) { return loadPlantConfig(s).star_tracker; },
      [](const StarTrackerParams& p) { validate(p); });
}

TEST(ParamTable, SpacecraftActuatorsAndOrbitShareEveryBound) {
  expectOneBoundPerField<Spacecraft>(
      spacecraftParamTable(), "spacecraft",
      [](const MapParamSource& s) { return loadPlantConfig(s).spacecraft; },
      [](const Spacecraft& p) { finalizeSpacecraft(p); });
  // One surface of the shipped set, checked as part of its spacecraft.
  const Spacecraft shipped = loadPlantConfig(shippedConfig()).spacecraft;
  expectOneBoundPerField<Surface>(
      surfaceParamTable(), "spacecraft/surfaces/x_plus",
      [](const MapParamSource& s) {
        for (const Surface& f : loadPlantConfig(s).spacecraft.surfaces) {
          if (f.name == "x_plus") return f;
        }
        throw std::logic_error("no surface x_plus");
      },
      [&shipped](const Surface& f) {
        Spacecraft sc = shipped;
        sc.surfaces = {f};
        finalizeSpacecraft(sc);
      });
  expectOneBoundPerField<JetSet>(
      jetSetTable(), "actuators/jets",
      [](const MapParamSource& s) { return loadPlantConfig(s).jets; },
      [](const JetSet& j) {
        std::array<Vec3, 4> positions_G;
        positions_G.fill(Vec3::Zero());
        makeJetSet(j.thrust_N, j.isp_s, j.min_impulse_bit_Ns, positions_G, {}, Vec3::Zero());
      });
  expectOneBoundPerField<WheelSet>(
      wheelSetTable(), "actuators/wheels",
      [](const MapParamSource& s) { return loadPlantConfig(s).wheels; },
      [](const WheelSet& w) {
        std::array<Vec3, 4> axes;
        for (int i = 0; i < 4; ++i) axes[i] = w.A_rw.col(i);
        makeWheelSet(axes, w.max_torque_Nm, w.max_momentum_Nms);
      });
  expectOneBoundPerField<OrbitParams>(
      orbitParamTable(), "orbit", [](const MapParamSource& s) { return loadPlantConfig(s).orbit; },
      [](const OrbitParams& p) { KeplerOrbit check(p); });
}

TEST(ParamTable, EnvironmentControlAndMissionShareEveryBound) {
  // Each Sun table checked with its model chosen (validate checks the models in use).
  const auto sunWith = [](SunModelKind model, EclipseModelKind eclipse) {
    return [model, eclipse](const SunParams& p) {
      SunParams q = p;
      q.model = model;
      q.eclipse = eclipse;
      validate(q);
    };
  };
  const auto onboardSun = [](const MapParamSource& s) { return loadOnboardConfig(s).sun; };
  expectOneBoundPerField<SunParams>(sunReportTable(), "environment", onboardSun,
                                    sunWith(SunModelKind::kReport, EclipseModelKind::kCylindrical));
  expectOneBoundPerField<SunParams>(
      sunEphemerisTable(), "environment", onboardSun,
      sunWith(SunModelKind::kEphemeris, EclipseModelKind::kCylindrical));
  expectOneBoundPerField<SunParams>(sunConicalTable(), "environment", onboardSun,
                                    sunWith(SunModelKind::kEphemeris, EclipseModelKind::kConical));
  expectOneBoundPerField<EnvironmentParams>(
      environmentParamTable(), "environment",
      [](const MapParamSource& s) { return loadPlantConfig(s).environment; },
      [](const EnvironmentParams& p) { validate(p); });
  expectOneBoundPerField<DetumbleParams>(
      detumbleParamTable(), "control/detumble",
      [](const MapParamSource& s) { return loadOnboardConfig(s).control.detumble; },
      [](const DetumbleParams& p) { validate(p); });
  const PointingParams pointing = loadOnboardConfig(shippedConfig()).control.pointing;
  for (const ActuatorConfig config : {ActuatorConfig::kJets, ActuatorConfig::kWheelsAndJets}) {
    const bool jets = config == ActuatorConfig::kJets;
    expectOneBoundPerField<PointingGainSet>(
        pointingGainSetTable(config), "control",
        [jets](const MapParamSource& s) {
          const PointingParams p = loadOnboardConfig(s).control.pointing;
          return jets ? p.jets : p.wheels;
        },
        [jets, &pointing](const PointingGainSet& g) {
          PointingParams p = pointing;
          (jets ? p.jets : p.wheels) = g;
          validate(p);
        });
  }
  expectOneBoundPerField<PointingParams>(
      pointingParamTable(), "control/pointing",
      [](const MapParamSource& s) { return loadOnboardConfig(s).control.pointing; },
      [](const PointingParams& p) { validate(p); });
  expectOneBoundPerField<MissionParams>(
      missionParamTable(), "mission",
      [](const MapParamSource& s) { return loadPlantConfig(s).mission; },
      [](const MissionParams& p) { validate(p); });
}

TEST(ParamTable, KeysOutsideTheTablesKeepTheirChecks) {
  // A detumble gain is a scale times weights; both are checked by key, their product by
  // validate().
  MapParamSource s = shippedConfig();
  s.set("control/detumble/coarse_gain_nms", -0.8);
  EXPECT_EQ(configErrorOf([&] { loadOnboardConfig(s); }),
            "control/detumble/coarse_gain_nms: must be positive, got -0.8");
  s = shippedConfig();
  s.set("control/detumble/fine_axis_weights", std::vector<double>{0.5, 0.0, 1.0});
  EXPECT_EQ(configErrorOf([&] { loadOnboardConfig(s); }),
            "control/detumble/fine_axis_weights: every element must be positive, got 0");
  DetumbleParams d = loadOnboardConfig(shippedConfig()).control.detumble;
  d.k_w2_Nms(1) = 0.0;
  EXPECT_THROW(validate(d), std::invalid_argument);
  // An override names the key as written.
  s = shippedConfig();
  s.set("plant/orbit/mu_km3_s2", -1.0);
  EXPECT_EQ(configErrorOf([&] { loadPlantConfig(s); }),
            "plant/orbit/mu_km3_s2: must be positive, got -1");
  s = shippedConfig();
  s.set("plant/spacecraft/mass_kg", 0.0);
  EXPECT_EQ(configErrorOf([&] { loadPlantConfig(s); }),
            "plant/spacecraft/mass_kg: must be positive, got 0");
  // The apocenter below the pericenter: both the loader and validate() refuse it.
  s = shippedConfig();
  s.set("orbit/apocenter_altitude_km", 100.0);
  EXPECT_EQ(configErrorOf([&] { loadPlantConfig(s); }),
            "orbit/apocenter_altitude_km: must not be below pericenter_altitude_km");
  OrbitParams o = loadPlantConfig(shippedConfig()).orbit;
  o.apocenter_altitude_m = 0.5 * o.pericenter_altitude_m;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

TEST(ParamTable, AtmosphereColumnsAndRowsShareTheRowBounds) {
  // A column is a list, one element per row: each element against its member's bounds.
  MapParamSource s = shippedConfig();
  std::vector<double> rho = s.getDoubleList("environment/atmosphere/density_kg_km3");
  rho[1] = 0.0;
  s.set("environment/atmosphere/density_kg_km3", rho);
  EXPECT_EQ(configErrorOf([&] { loadPlantConfig(s); }),
            "environment/atmosphere/density_kg_km3: every element must be positive, got 0");
  std::vector<AtmosphereRow> rows = loadPlantConfig(shippedConfig()).atmosphere->rows();
  rows[1].scale_height_m = -1.0;
  try {
    ExponentialAtmosphere bad(rows);
    ADD_FAILURE() << "a negative scale height accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row 1: AtmosphereRow.scale_height_m"), std::string::npos)
        << e.what();
  }
  // A density scale of 0 leaves no exponential atmosphere: refused by its key (the loader
  // once took [0, 100], and the rows' check then refused it under altitude_km).
  s = shippedConfig();
  s.set("environment/atmosphere/density_scale", 0.0);
  EXPECT_EQ(configErrorOf([&] { loadPlantConfig(s); }),
            "environment/atmosphere/density_scale: must be in (0, 100], got 0");
}

TEST(ParamTable, AnInfiniteEndMapsThroughADecreasingUnitToAnOpenEnd) {
  // The Earth's rotation period (0, inf) [s] is a rate 2 pi / T in (0, inf) [rad/s].
  const Bounds rate = Bounds::positive().mapped(units::periodToRate().to_si);
  EXPECT_EQ(rate.lo, 0.0);
  EXPECT_TRUE(rate.lo_open);
  EXPECT_FALSE(std::isfinite(rate.hi));
  EXPECT_TRUE(rate.contains(7.29e-5));
  EXPECT_FALSE(rate.contains(0.0));
  const Bounds day = Bounds::closed(1.0, 2.0).mapped(units::periodToRate().to_si);
  EXPECT_EQ(day.lo, kTwoPi / 2.0);
  EXPECT_EQ(day.hi, kTwoPi);
}

TEST(ParamTable, TheBoundsTheTwoValidationsOnceDisagreedOn) {
  // The dipole noise's correlation time is positive even without noise (finalizeSpacecraft
  // once asked for it only with sigma > 0; the loader always did).
  Spacecraft sc = loadPlantConfig(shippedConfig()).spacecraft;
  sc.dipole_noise_sigma_Am2 = 0.0;
  sc.dipole_noise_tau_s = 0.0;
  EXPECT_THROW(finalizeSpacecraft(sc), std::invalid_argument);
  // The Sun model's keys are bounded as the loader bounds them: the ephemeris knot in
  // [1e-3, 3600] s (SunModel once took any positive knot).
  SunParams sun = loadOnboardConfig(shippedConfig()).sun;
  sun.ephemeris_knot_s = 1e-4;
  EXPECT_THROW(validate(sun), std::invalid_argument);

  // Fractions of a torque are open at both ends (the loader once took [1e-3, 0.99]).
  MapParamSource s = shippedConfig();
  s.set("allocation/fault_detection/stuck_jet_torque_fraction", 0.995);
  EXPECT_EQ(loadOnboardConfig(s).fault_detection.stuck_jet_torque_fraction, 0.995);
  s.set("allocation/fault_detection/persistence_s", -1.0);
  EXPECT_EQ(configErrorOf([&] { loadOnboardConfig(s); }),
            "allocation/fault_detection/persistence_s: must be positive, got -1");
  // A gate probability is any probability strictly inside (0, 1) (the loader once stopped at
  // 1 - 1e-12).
  s = shippedConfig();
  s.set("estimator/mekf/gate_probability", 1.0 - 1e-14);
  EXPECT_EQ(loadOnboardConfig(s).estimator.mekf.gate_probability, 1.0 - 1e-14);
  s.set("estimator/mekf/gate_probability", 1.0);
  EXPECT_EQ(configErrorOf([&] { loadOnboardConfig(s); }),
            "estimator/mekf/gate_probability: must be in (0, 1), got 1");
}

TEST(SharedConfig, BothSidesReadTheSharedKeysThroughOneLoader) {
  const MapParamSource config = shippedConfig();
  const SharedConfig plant = loadSharedConfig(sideView(config, ConfigSide::kPlant));
  const PlantConfig p = loadPlantConfig(config);
  const OnboardConfig o = loadOnboardConfig(config);
  EXPECT_EQ(p.epoch_utc, plant.epoch_utc);
  EXPECT_EQ(o.epoch_utc, plant.epoch_utc);
  EXPECT_EQ(p.control_period_s, plant.control_period_s);
  EXPECT_EQ(o.control_period_s, plant.control_period_s);
  // The same message for either side; an override names its side's key as written.
  MapParamSource bad = config;
  bad.set("mission/control_period_s", 20.0);
  const std::string expected = "mission/control_period_s: must be in [0.0001, 10], got 20";
  EXPECT_EQ(configErrorOf([&] { loadPlantConfig(bad); }), expected);
  EXPECT_EQ(configErrorOf([&] { loadOnboardConfig(bad); }), expected);
  bad = config;
  bad.set("plant/spacecraft/mass_kg", -1.0);
  EXPECT_EQ(configErrorOf([&] { loadPlantConfig(bad); }),
            "plant/spacecraft/mass_kg: must be positive, got -1");
  EXPECT_NO_THROW(loadOnboardConfig(bad));
}

}  // namespace
}  // namespace adcs
