// Spacecraft model, atmosphere, disturbance torques and the truth dynamics: against the
// report's tables and equations, hand computations and conservation laws.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/truth_dynamics.h"

using namespace adcs;

namespace {

MapParamSource config() { return loadConfigDirectory(ADCS_CONFIG_DIR); }

Spacecraft defaultSpacecraft() {
  const MapParamSource c = config();
  return loadSpacecraft(ParamReader(c, "spacecraft"));
}

std::string loadError(const MapParamSource& c) {
  try {
    loadPlantConfig(c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Spacecraft, ReportInertiaAndGeometry) {
  // Report eqs. (3)-(5): I = M (Ly^2 + Lz^2) / 12 etc. = 0.033333, 0.066667, 0.086667.
  const Spacecraft sc = defaultSpacecraft();
  const double M = 8.0, Lx = 0.3, Ly = 0.2, Lz = 0.1;
  EXPECT_NEAR(sc.inertia_B(0, 0), M * (Ly * Ly + Lz * Lz) / 12, 1e-15);
  EXPECT_NEAR(sc.inertia_B(1, 1), M * (Lx * Lx + Lz * Lz) / 12, 1e-15);
  EXPECT_NEAR(sc.inertia_B(2, 2), M * (Lx * Lx + Ly * Ly) / 12, 1e-15);
  EXPECT_NEAR(sc.inertia_B(0, 0), 0.033333, 1e-6);
  EXPECT_NEAR(sc.inertia_B(2, 2), 0.086667, 1e-6);
  ASSERT_EQ(sc.surfaces.size(), 8u);  // table 3
  double area = 0.0;
  for (const auto& s : sc.surfaces) area += s.area_m2;
  EXPECT_NEAR(area, 2 * (0.02 + 0.03 + 0.06) + 0.2, 1e-15);
  for (const auto& s : sc.surfaces) {
    EXPECT_LT((s.lever_B - (s.position_G - Vec3(0.015, 0.015, 0.015))).norm(), 1e-15);
  }
}

TEST(Spacecraft, BadConfigurationNamesTheKey) {
  MapParamSource c = config();
  c.set("spacecraft/inertia_kgm2", std::vector<double>{-0.03, 0, 0, 0, 0.06, 0, 0, 0, 0.08});
  EXPECT_NE(loadError(c).find("spacecraft/inertia_kgm2"), std::string::npos) << loadError(c);
  c = config();
  c.set("spacecraft/inertia_kgm2", std::vector<double>{NAN, 0, 0, 0, 0.06, 0, 0, 0, 0.08});
  EXPECT_NE(loadError(c).find("spacecraft/inertia_kgm2"), std::string::npos) << loadError(c);
  c = config();
  c.set("spacecraft/inertia_kgm2", std::vector<double>{0.03, 0.01, 0, 0, 0.06, 0, 0, 0, 0.08});
  EXPECT_NE(loadError(c).find("symmetric"), std::string::npos) << loadError(c);
  c = config();
  c.erase("spacecraft/mass_kg");
  EXPECT_NE(loadError(c).find("spacecraft/mass_kg"), std::string::npos) << loadError(c);
  c = config();
  c.set("spacecraft/surfaces/x_plus/area_m2", -1.0);
  EXPECT_NE(loadError(c).find("spacecraft/surfaces/x_plus/area_m2"), std::string::npos);
  c = config();
  c.set("spacecraft/drag_coefficient", std::string("big"));
  EXPECT_NE(loadError(c).find("spacecraft/drag_coefficient"), std::string::npos);
  c = config();
  c.set("orbit/apocenter_altitude_km", 100.0);
  EXPECT_NE(loadError(c).find("orbit/apocenter_altitude_km"), std::string::npos);
  c = config();
  c.set("environment/igrf_file", std::string("data/no_such_file.txt"));
  EXPECT_NE(loadError(c).find("no_such_file.txt"), std::string::npos) << loadError(c);
  c = config();
  c.set("environment/torques", std::vector<std::string>{"gg", "xx"});
  EXPECT_NE(loadError(c).find("environment/torques"), std::string::npos);
}

TEST(Spacecraft, UnparseableCoefficientsFileIsNamed) {
  const std::string path = ::testing::TempDir() + "/broken_igrf.txt";
  std::ofstream(path) << "this is not an IGRF table\n";
  MapParamSource c = config();
  c.set("environment/igrf_file", path);
  const PlantConfig plant = loadPlantConfig(c);
  try {
    makeEnvironment(plant);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Atmosphere, Table9AndDecisionsRowRule) {
  const MapParamSource c = config();
  const ExponentialAtmosphere atm = loadAtmosphere(ParamReader(c, "environment/atmosphere"));
  // At a reference altitude the density is the table value (kg/km^3 x 1e-9 -> kg/m^3).
  EXPECT_NEAR(atm.density_kg_m3(400e3), 3.725e-3 * 1e-9, 1e-24);
  EXPECT_NEAR(atm.density_kg_m3(600e3), 1.454e-4 * 1e-9, 1e-24);
  // 420 km uses the 400 km row: rho = 3.725e-12 exp(-20 / 58.515).
  EXPECT_NEAR(atm.density_kg_m3(420e3), 3.725e-12 * std::exp(-20.0 / 58.515), 1e-25);
  // 599.9 km still uses the 500 km row (largest h(k) <= h).
  EXPECT_NEAR(atm.density_kg_m3(599.9e3), 6.967e-13 * std::exp(-99.9 / 63.822), 1e-25);
  // Below 250 km the 250 km row, above 1000 km the 1000 km row.
  EXPECT_NEAR(atm.density_kg_m3(200e3), 7.248e-11 * std::exp(50.0 / 45.546), 1e-22);
  EXPECT_NEAR(atm.density_kg_m3(1200e3), 3.019e-15 * std::exp(-200.0 / 268.0), 1e-27);
}

TEST(Torques, GravityGradientMatchesEq21AndVanishesAtEquilibria) {
  const Spacecraft sc = defaultSpacecraft();
  const double mu = 398600.4418e9, r = 6878137.0;
  // Principal axes along the radius: zero torque.
  for (const Vec3& c : {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)}) {
    EXPECT_LT(gravityGradientTorque(mu, r * c, sc.inertia_B).norm(), 1e-20);
  }
  // Eq. (21) component by component at a generic direction.
  const Vec3 c = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 T = gravityGradientTorque(mu, r * c, sc.inertia_B);
  const double Ix = sc.inertia_B(0, 0), Iy = sc.inertia_B(1, 1), Iz = sc.inertia_B(2, 2);
  const double k = 3 * mu / (r * r * r);
  EXPECT_NEAR(T.x(), -k * (Iy - Iz) * c.y() * c.z(), 1e-22);
  EXPECT_NEAR(T.y(), -k * (Iz - Ix) * c.x() * c.z(), 1e-22);
  EXPECT_NEAR(T.z(), -k * (Ix - Iy) * c.x() * c.y(), 1e-22);
}

TEST(Torques, DragHandComputedAndEdgeOnFace) {
  // One plate: normal +x, 0.02 m^2 at [0.15, 0, 0] from the centre, CoM [0.015]^3.
  Spacecraft sc = defaultSpacecraft();
  for (const Surface& s : defaultSpacecraft().surfaces) {
    if (s.name == "x_plus") sc.surfaces = {s};
  }
  ASSERT_EQ(sc.surfaces.size(), 1u);
  const double rho = 3.725e-12, v = 7700.0, cd = 2.1;
  // Flow along +x body (the face looks into the wind): F = -1/2 rho cd v^2 A x_hat,
  // r = [0.135, -0.015, -0.015], force [-F, 0, 0]: T = r x F = [0, +0.015 F, -0.015 F].
  const double F = 0.5 * rho * cd * v * v * 0.02;
  const Vec3 T = dragTorque(sc, rho, Vec3(v, 0, 0));
  EXPECT_NEAR(T.x(), 0.0, 1e-20);
  EXPECT_NEAR(T.y(), 0.015 * F, 1e-18);
  EXPECT_NEAR(T.z(), -0.015 * F, 1e-18);
  // Edge-on (flow in the face plane) and from behind: no force, no torque.
  EXPECT_EQ(dragTorque(sc, rho, Vec3(0, v, 0)).norm(), 0.0);
  EXPECT_EQ(dragTorque(sc, rho, Vec3(0, 0.6 * v, -0.8 * v)).norm(), 0.0);
  EXPECT_EQ(dragTorque(sc, rho, Vec3(-v, 0, 0)).norm(), 0.0);
}

TEST(Torques, SrpHandComputedAndMagneticSign) {
  // Sun along +z body: lit faces z_plus (0.06 m^2, rho_s 0.5, rho_d 0.1) and panel_plus
  // (0.10 m^2, rho_s 0.8, rho_d 0.1), both at [0, 0, 0.05]; eq. (31) with s = n:
  // F = -P A (1 + rho_s + 2/3 rho_d) z, lever r = [-0.015, -0.015, 0.035].
  const Spacecraft sc = defaultSpacecraft();
  const double P = 1358.0 / 299792458.0;
  const double Fz = -P * (0.06 * (1 + 0.5 + 0.2 / 3) + 0.10 * (1 + 0.8 + 0.2 / 3));
  const Vec3 r(-0.015, -0.015, 0.035);
  const Vec3 expected = r.cross(Vec3(0, 0, Fz));
  EXPECT_LT((srpTorque(sc, P, Vec3::UnitZ()) - expected).norm(), 1e-20);
  EXPECT_GT(expected.norm(), 0.0);
  EXPECT_EQ(srpTorque(sc, 0.0, Vec3::UnitZ()).norm(), 0.0);  // eclipse: P scaled to zero
  // T = m x b (eq. 28): m along x, b along y gives +z.
  EXPECT_LT((magneticTorque(Vec3(1e-3, 0, 0), Vec3(0, 2e-5, 0)) - Vec3(0, 0, 2e-8)).norm(), 1e-25);
}

class TruthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_ = config();
    plant_ = loadPlantConfig(cfg_);
    env_ = makeEnvironment(plant_);
  }
  MapParamSource cfg_;
  PlantConfig plant_;
  std::unique_ptr<Environment> env_;
};

TEST_F(TruthTest, TorqueFreeMotionConservesMomentumAndEnergy) {
  // Rigid body, no torque: |H| and kinetic energy are constants (Euler's equations);
  // the report's initial rate, 0.1 s ticks with the configured RK4 substeps, 600 s:
  // drift below 1e-9 relative.
  TruthDynamics truth(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::none(), 1,
                      plant_.mission.physics_substeps);
  TruthState s =
      truth.initialState(0.0, Mat3::Identity(), Vec3(12, -9, -11) * kDegToRad, Vec4::Zero());
  const Vec3 H0 = truth.angularMomentum_N(s);
  const double E0 = truth.kineticEnergy_J(s);
  for (int k = 0; k < 6000; ++k) truth.step(s, 0.1, ActuatorCommand{});
  EXPECT_NEAR(s.t_s, 600.0, 1e-9);
  EXPECT_LT((truth.angularMomentum_N(s) - H0).norm() / H0.norm(), 1e-9);
  EXPECT_LT(std::abs(truth.kineticEnergy_J(s) - E0) / E0, 1e-9);
  EXPECT_TRUE(isRotation(s.A_BN, 1e-12));
}

TEST_F(TruthTest, SpinningWheelsWithoutTorqueConserveTotalMomentum) {
  TruthDynamics truth(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::none(), 1,
                      plant_.mission.physics_substeps);
  TruthState s = truth.initialState(0.0, R1(0.3) * R3(-1.0), Vec3(0.02, -0.05, 0.03),
                                    Vec4(0.015, -0.01, 0.005, 0.012));
  const Vec3 H0 = truth.angularMomentum_N(s);
  const double E0 = truth.kineticEnergy_J(s);
  for (int k = 0; k < 6000; ++k) truth.step(s, 0.1, ActuatorCommand{});
  EXPECT_LT((truth.angularMomentum_N(s) - H0).norm() / H0.norm(), 1e-9);
  // The wheels add a fast (|A h| / I ~ 0.5 rad/s) nutation: the energy holds to 1e-7.
  EXPECT_LT(std::abs(truth.kineticEnergy_J(s) - E0) / E0, 1e-7);
  // Wheel torques are internal: commanding them keeps the total momentum.
  ActuatorCommand u;
  u.h_dot_rw_Nm = Vec4(1e-3, -2e-3, 5e-4, 0.0);
  for (int k = 0; k < 50; ++k) truth.step(s, 0.1, u);
  EXPECT_LT((truth.angularMomentum_N(s) - H0).norm() / H0.norm(), 1e-9);
}

TEST_F(TruthTest, JetsChangeMomentumByTheirImpulseAndBurnPropellant) {
  // One open jet for 10 s, no disturbances: Delta H_N = integral of A_BN^T T_thr,1 dt and
  // propellant = 10 s x F / (Isp g0) (docs/model.md "Actuators").
  TruthDynamics truth(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::none(), 1);
  TruthState s = truth.initialState(0.0, Mat3::Identity(), Vec3::Zero(), Vec4::Zero());
  ActuatorCommand u;
  u.jet_on = {true, false, false, false};
  Vec3 impulse_N = Vec3::Zero();
  for (int k = 0; k < 100; ++k) {
    const Mat3 A0 = s.A_BN;
    truth.step(s, 0.1, u);
    impulse_N += 0.5 * (A0 + s.A_BN).transpose() * plant_.jets.torque_B.col(0) * 0.1;
  }
  // (The trapezoidal impulse is second-order accurate: 1e-4 relative.)
  EXPECT_LT((truth.angularMomentum_N(s) - impulse_N).norm(), 1e-4 * impulse_N.norm());
  EXPECT_NEAR(s.propellant_used_kg, 10.0 * 0.005 / (150.0 * 9.80665), 1e-15);
}

TEST_F(TruthTest, WheelLimitsAreEnforcedByTheHardware) {
  // 3.2 mN m torque and 0.020 N m s momentum per wheel (report table 8).
  const Vec4 r = limitWheelRates(Vec4(1.0, -1.0, 1e-3, -1e-3), Vec4(0.0, 0.0, 0.0199, -0.0199),
                                 plant_.wheels, 0.1);
  EXPECT_DOUBLE_EQ(r(0), 0.0032);
  EXPECT_DOUBLE_EQ(r(1), -0.0032);
  EXPECT_NEAR(r(2), 1e-3, 1e-15);  // lands exactly on the limit
  EXPECT_NEAR(r(3), -1e-3, 1e-15);
  const Vec4 at =
      limitWheelRates(Vec4(1e-3, -1e-3, 0, 0), Vec4(0.02, -0.02, 0, 0), plant_.wheels, 0.1);
  EXPECT_EQ(at(0), 0.0);
  EXPECT_EQ(at(1), 0.0);
}

// One definition of what a wheel can do in a tick (issue 10, seam 1): the hardware applies
// exactly the rates limitWheelRates gives, which is also what the allocator commands, over a
// grid of momenta inside, at and beyond the limit and commands inside and beyond the torque
// limit, in both directions.
TEST_F(TruthTest, TheHardwareAppliesTheSharedWheelLimit) {
  TruthDynamics truth(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::none(), 1);
  const double h_max = plant_.wheels.max_momentum_Nms;
  const std::vector<double> momenta = {0.0,   0.5 * h_max,  h_max - 1e-5,
                                       h_max, h_max + 2e-3, -h_max - 2e-3};
  const std::vector<double> commands = {0.0, 1e-4, -1e-4, 3.2e-3, -5e-3, 1.0};
  for (double h0 : momenta) {
    for (double cmd : commands) {
      TruthState s = truth.initialState(0.0, Mat3::Identity(), Vec3::Zero(), Vec4::Constant(h0));
      ActuatorCommand u;
      u.h_dot_rw_Nm = Vec4(cmd, -cmd, 0.5 * cmd, -0.5 * cmd);
      const Vec4 expected = limitWheelRates(u.h_dot_rw_Nm, s.h_rw_Nms, plant_.wheels, 0.1);
      const ActuatorEffect e = truth.step(s, 0.1, u);
      EXPECT_EQ(e.h_dot_rw_Nm, expected) << "h0 " << h0 << " cmd " << cmd;
    }
  }
}

TEST_F(TruthTest, DisturbancesAreSeparatelyAvailableAndSumUp) {
  TruthDynamics truth(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::all(), 7);
  // t = 2800 s: sunlit with the ephemeris Sun (at t0 the spacecraft is at +X, in the shadow
  // of the September-equinox Sun at -X).
  TruthState s = truth.initialState(2800.0, R2(0.4) * R3(0.3), Vec3::Zero(), Vec4::Zero());
  const DisturbanceTorques d = truth.disturbances(s);
  for (const Vec3& t : {d.gg_B, d.ad_B, d.mf_B, d.srp_B}) EXPECT_GT(t.norm(), 0.0);
  EXPECT_LT((d.total_B() - (d.gg_B + d.ad_B + d.mf_B + d.srp_B)).norm(), 1e-25);
  // Magnitudes in the report's figures 2-3 range for a 6U CubeSat at 400 km: drag and
  // magnetic ~1e-7..1e-6 N m, gravity gradient ~1e-8..1e-7, SRP ~1e-8..1e-7.
  EXPECT_GT(d.mf_B.norm(), 1e-8);
  EXPECT_LT(d.mf_B.norm(), 1e-5);
  EXPECT_LT(d.gg_B.norm(), 1e-6);
  EXPECT_LT(d.srp_B.norm(), 1e-6);
  // The same seed gives the same trajectory; another seed different dipole noise.
  TruthDynamics again(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::all(), 7);
  TruthState s2 = again.initialState(2800.0, R2(0.4) * R3(0.3), Vec3::Zero(), Vec4::Zero());
  TruthDynamics other(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::all(), 8);
  TruthState s3 = other.initialState(2800.0, R2(0.4) * R3(0.3), Vec3::Zero(), Vec4::Zero());
  for (int k = 0; k < 200; ++k) {
    truth.step(s, 0.1, ActuatorCommand{});
    again.step(s2, 0.1, ActuatorCommand{});
    other.step(s3, 0.1, ActuatorCommand{});
  }
  EXPECT_EQ(s.omega_BN_B, s2.omega_BN_B);
  EXPECT_NE(s.omega_BN_B, s3.omega_BN_B);
}

TEST_F(TruthTest, SrpVanishesInEclipse) {
  // The report's eclipse (t ~ 2800 s is mid-eclipse with the report Sun) has no SRP.
  cfg_.set("environment/sun_model", std::string("report"));
  plant_ = loadPlantConfig(cfg_);
  env_ = makeEnvironment(plant_);
  TruthDynamics truth(plant_.spacecraft, plant_.jets, plant_.wheels, *env_, TorqueSet::all(), 1);
  TruthState s = truth.initialState(2800.0, Mat3::Identity(), Vec3::Zero(), Vec4::Zero());
  EXPECT_EQ(truth.environmentAt(2800.0).lit_fraction, 0.0);
  EXPECT_EQ(truth.disturbances(s).srp_B.norm(), 0.0);
  TruthState lit = truth.initialState(100.0, Mat3::Identity(), Vec3::Zero(), Vec4::Zero());
  EXPECT_GT(truth.disturbances(lit).srp_B.norm(), 0.0);
}

TEST_F(TruthTest, GustsArePiecewiseConstantAndBounded) {
  // docs/model.md: random direction, magnitude uniform in [0, 300 km/h], redrawn every 10 s.
  double max_speed = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 g = env_->gust_N(10.0 * k + 0.05);
    EXPECT_EQ(g, env_->gust_N(10.0 * k + 9.95));
    max_speed = std::max(max_speed, g.norm());
  }
  EXPECT_LE(max_speed, 300.0 / 3.6 + 1e-12);
  EXPECT_GT(max_speed, 0.95 * 300.0 / 3.6);
  EXPECT_NE(env_->gust_N(5.0), env_->gust_N(15.0));
}
