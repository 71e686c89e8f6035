// Unit tests of the actuator hardware models (jets and reaction wheels).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/map_param_source.h"

namespace adcs {
namespace {

// Report table 7 with L = [0.3, 0.2, 0.1] m (report section 4): [-Lx/2, -/+Ly/4, -/+Lz/4].
const std::array<Vec3, 4> kJetPositions_G = {Vec3(-0.15, -0.05, -0.025), Vec3(-0.15, 0.05, -0.025),
                                             Vec3(-0.15, 0.05, 0.025), Vec3(-0.15, -0.05, 0.025)};
// Report table 7 inclinations [deg].
const std::array<double, 4> kJetInclinations_deg = {-25.0, -155.0, 155.0, 25.0};
// docs/model.md "Spacecraft": CoM from the geometric centre [m].
const Vec3 kCom_G(0.015, 0.015, 0.015);
// Report table 6.
constexpr double kThrust_N = 0.005;
constexpr double kIsp_s = 150.0;
constexpr double kMinImpulseBit_Ns = 1.7e-4;
// Report table 8.
constexpr double kMaxTorque_Nm = 0.0032;
constexpr double kMaxMomentum_Nms = 0.020;
// Report section 6.2: columns of A_RW times sqrt(3).
const std::array<Vec3, 4> kWheelAxes = {Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(1, 1, 1),
                                        Vec3(-1, 1, 1)};

std::array<double, 4> inclinationsRad() {
  std::array<double, 4> a{};
  for (int j = 0; j < 4; ++j) a[j] = kJetInclinations_deg[j] * kDegToRad;
  return a;
}

JetSet reportJets() {
  return makeJetSet(kThrust_N, kIsp_s, kMinImpulseBit_Ns, kJetPositions_G, inclinationsRad(),
                    kCom_G);
}

WheelSet reportWheels() { return makeWheelSet(kWheelAxes, kMaxTorque_Nm, kMaxMomentum_Nms); }

// The content of config/actuators.yaml, flattened as a YAML/ROS source would deliver it.
MapParamSource actuatorSource() {
  MapParamSource s;
  s.set("actuators/jets/thrust_n", kThrust_N);
  s.set("actuators/jets/isp_s", kIsp_s);
  s.set("actuators/jets/min_impulse_bit_ns", kMinImpulseBit_Ns);
  s.set("actuators/jets/latch_valve", true);
  for (int j = 0; j < 4; ++j) {
    const std::string p = "actuators/jets/jet_" + std::to_string(j + 1) + "/";
    const Vec3& r = kJetPositions_G[j];
    s.set(p + "position_m", std::vector<double>{r.x(), r.y(), r.z()});
    s.set(p + "inclination_deg", kJetInclinations_deg[j]);
  }
  s.set("actuators/wheels/max_torque_nm", kMaxTorque_Nm);
  s.set("actuators/wheels/max_momentum_nms", kMaxMomentum_Nms);
  for (int i = 0; i < 4; ++i) {
    const Vec3& a = kWheelAxes[i];
    s.set("actuators/wheels/rw_" + std::to_string(i + 1) + "/axis",
          std::vector<double>{a.x(), a.y(), a.z()});
  }
  return s;
}

// Run f, expect ConfigError whose message contains `key`.
template <typename F>
void expectConfigErrorNaming(F f, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "expected ConfigError naming " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(Jets, TorqueMatrixMatchesReportEq12) {
  // Report eq. (12), printed with 4 decimals of 1e-4 N m: rounding error <= 0.5e-8 N m.
  Mat34 report;
  report << -0.4391, 1.0730, 0.2864, -0.9204,  //
      -3.4866, -3.4866, 3.4866, 3.4866,        //
      7.4770, -7.4770, -7.4770, 7.4770;
  report *= 1e-4;
  const JetSet jets = reportJets();
  const double max_err = (jets.torque_B - report).cwiseAbs().maxCoeff();
  EXPECT_LE(max_err, 0.5e-8 + 1e-15) << "max |T_thr - eq.12| = " << max_err;
}

TEST(Jets, ColumnOneMatchesHandComputation) {
  // Independent hand computation of jet 1: r = p - CoM = [-0.165, -0.065, -0.040] m,
  // F d = F [0, -cos 25deg, -sin 25deg] (delta = -25 deg), T = r x F d by components.
  const double c = std::cos(25.0 * kDegToRad), s = std::sin(25.0 * kDegToRad);
  const Vec3 expected(kThrust_N * (0.065 * s - 0.040 * c),  // ry Fz - rz Fy
                      -kThrust_N * 0.165 * s,               // rz Fx - rx Fz
                      kThrust_N * 0.165 * c);               // rx Fy - ry Fx
  const JetSet jets = reportJets();
  EXPECT_LE((Vec3(jets.torque_B.col(0)) - expected).norm(), 1e-12);
  EXPECT_LE((jets.position_B[0] - Vec3(-0.165, -0.065, -0.040)).norm(), 1e-15);
}

TEST(Jets, DirectionsAndSymmetry) {
  const JetSet jets = reportJets();
  for (int j = 0; j < 4; ++j) {
    // Unit direction d = [0, -cos, sin] in the y-z plane (docs/model.md "Actuators").
    EXPECT_NEAR(jets.direction_B[j].norm(), 1.0, 1e-15);
    EXPECT_EQ(jets.direction_B[j].x(), 0.0);
    EXPECT_LE((Vec3(jets.force_B.col(j)) - kThrust_N * jets.direction_B[j]).norm(), 1e-18);
  }
  // Table 7 is symmetric: jets 1/3 and 2/4 thrust in opposite directions, so the net force
  // of all four jets vanishes and the four torques form cancelling couples (closed form).
  EXPECT_LE(jets.force_B.rowwise().sum().norm(), 1e-18);
  EXPECT_LE(jets.torque_B.rowwise().sum().norm(), 1e-18);
}

TEST(Jets, MassFlowPerJet) {
  const JetSet jets = reportJets();
  // docs/model.md "Actuators": F / (Isp g0), g0 = 9.80665 m/s^2 -> 3.39905e-6 kg/s.
  EXPECT_DOUBLE_EQ(jets.massFlowPerJet_kg_s(), 0.005 / (150.0 * 9.80665));
  EXPECT_NEAR(jets.massFlowPerJet_kg_s(), 3.39905e-6, 1e-11);
  // docs/model.md: a 0.1 s pulse gives 5e-4 N s, above the minimum impulse bit.
  EXPECT_GT(jets.thrust_N * 0.1, jets.min_impulse_bit_Ns);
}

TEST(Jets, InvalidValuesThrow) {
  const auto inc = inclinationsRad();
  EXPECT_THROW(makeJetSet(0.0, kIsp_s, kMinImpulseBit_Ns, kJetPositions_G, inc, kCom_G),
               std::invalid_argument);
  EXPECT_THROW(makeJetSet(-1e-3, kIsp_s, kMinImpulseBit_Ns, kJetPositions_G, inc, kCom_G),
               std::invalid_argument);
  EXPECT_THROW(makeJetSet(kThrust_N, 0.0, kMinImpulseBit_Ns, kJetPositions_G, inc, kCom_G),
               std::invalid_argument);
  EXPECT_THROW(makeJetSet(kThrust_N, kIsp_s, -1.0, kJetPositions_G, inc, kCom_G),
               std::invalid_argument);
  auto bad_positions = kJetPositions_G;
  bad_positions[2].y() = std::nan("");
  EXPECT_THROW(makeJetSet(kThrust_N, kIsp_s, kMinImpulseBit_Ns, bad_positions, inc, kCom_G),
               std::invalid_argument);
  try {
    makeJetSet(0.0, kIsp_s, kMinImpulseBit_Ns, kJetPositions_G, inc, kCom_G);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thrust_N"), std::string::npos) << e.what();
  }
}

TEST(Wheels, PseudoInverseMatchesReport) {
  const WheelSet w = reportWheels();
  // Report section 6.2: A_RW = 1/sqrt(3) [...], A_RW* = sqrt(3)/4 [...].
  Mat34 A;
  A << -1, 1, 1, -1,  //
      -1, -1, 1, 1,   //
      1, 1, 1, 1;
  A /= std::sqrt(3.0);
  Mat43 A_star;
  A_star << -1, -1, 1,  //
      1, -1, 1,         //
      1, 1, 1,          //
      -1, 1, 1;
  A_star *= std::sqrt(3.0) / 4.0;
  EXPECT_LE((w.A_rw - A).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((w.A_rw_pinv - A_star).cwiseAbs().maxCoeff(), 1e-12);
  // Moore-Penrose: A A+ = I3; A+ A symmetric; A+ A A+ = A+.
  EXPECT_LE((w.A_rw * w.A_rw_pinv - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((w.A_rw_pinv * w.A_rw - (w.A_rw_pinv * w.A_rw).transpose()).cwiseAbs().maxCoeff(),
            1e-15);
  EXPECT_LE((w.A_rw_pinv * w.A_rw * w.A_rw_pinv - w.A_rw_pinv).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(w.max_torque_Nm, kMaxTorque_Nm);
  EXPECT_EQ(w.max_momentum_Nms, kMaxMomentum_Nms);
}

TEST(Wheels, PseudoInverseOfSkewedAxes) {
  // Non-symmetric axes: the result satisfies the four Moore-Penrose conditions, which
  // define the pseudo-inverse uniquely: A X A = A, X A X = X, A X and X A symmetric.
  const std::array<Vec3, 4> axes = {Vec3(1, 0.2, 0), Vec3(0, 1, 0.3), Vec3(0.1, 0, 1),
                                    Vec3(1, 1, 1)};
  const WheelSet w = makeWheelSet(axes, kMaxTorque_Nm, kMaxMomentum_Nms);
  const Mat34& A = w.A_rw;
  const Mat43& X = w.A_rw_pinv;
  EXPECT_LE((A * X * A - A).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((X * A * X - X).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((A * X - (A * X).transpose()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((X * A - (X * A).transpose()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((A * X - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-14);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(w.A_rw.col(i).norm(), 1.0, 1e-15);
}

TEST(Wheels, InvalidAxesOrLimitsThrow) {
  // All four axes in the x-y plane: A A^T is singular.
  const std::array<Vec3, 4> coplanar = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0),
                                        Vec3(-1, 2, 0)};
  EXPECT_THROW(makeWheelSet(coplanar, kMaxTorque_Nm, kMaxMomentum_Nms), std::invalid_argument);
  // Four axes in a tilted plane (normal [1,1,1]), not exactly representable in binary.
  const std::array<Vec3, 4> tilted = {Vec3(1, -1, 0), Vec3(0, 1, -1), Vec3(1, 0, -1),
                                      Vec3(0.3, 0.4, -0.7)};
  EXPECT_THROW(makeWheelSet(tilted, kMaxTorque_Nm, kMaxMomentum_Nms), std::invalid_argument);
  // Nearly coplanar (out-of-plane components 1e-8): condition number of A_RW ~1e8, above
  // the documented 1e6 limit, rejected; with 1e-2 (condition ~1e2) accepted.
  const std::array<Vec3, 4> nearly = {Vec3(1, 0, 1e-8), Vec3(0, 1, 1e-8), Vec3(1, 1, 0),
                                      Vec3(-1, 2, 0)};
  EXPECT_THROW(makeWheelSet(nearly, kMaxTorque_Nm, kMaxMomentum_Nms), std::invalid_argument);
  const std::array<Vec3, 4> skewed = {Vec3(1, 0, 1e-2), Vec3(0, 1, 1e-2), Vec3(1, 1, 0),
                                      Vec3(-1, 2, 0)};
  EXPECT_NO_THROW(makeWheelSet(skewed, kMaxTorque_Nm, kMaxMomentum_Nms));
  auto zero_axis = kWheelAxes;
  zero_axis[1] = Vec3::Zero();
  EXPECT_THROW(makeWheelSet(zero_axis, kMaxTorque_Nm, kMaxMomentum_Nms), std::invalid_argument);
  EXPECT_THROW(makeWheelSet(kWheelAxes, 0.0, kMaxMomentum_Nms), std::invalid_argument);
  EXPECT_THROW(makeWheelSet(kWheelAxes, kMaxTorque_Nm, -0.02), std::invalid_argument);
}

TEST(Loaders, ReproduceDirectConstruction) {
  const MapParamSource src = actuatorSource();
  const ParamReader r(src, "actuators");
  const JetSet loaded = loadJetSet(r, kCom_G);
  const JetSet direct = reportJets();
  EXPECT_LE((loaded.torque_B - direct.torque_B).cwiseAbs().maxCoeff(), 1e-18);
  EXPECT_LE((loaded.force_B - direct.force_B).cwiseAbs().maxCoeff(), 1e-18);
  EXPECT_EQ(loaded.thrust_N, kThrust_N);
  EXPECT_EQ(loaded.isp_s, kIsp_s);
  EXPECT_EQ(loaded.min_impulse_bit_Ns, kMinImpulseBit_Ns);
  EXPECT_TRUE(loaded.latch_valve);   // config/actuators.yaml (beyond the report)
  EXPECT_FALSE(direct.latch_valve);  // makeJetSet: none unless the configuration says so
  const WheelSet w = loadWheelSet(r);
  // The loader normalises [-1,-1,1] to [-1,-1,1]/sqrt(3) (report section 6.2).
  EXPECT_LE((Vec3(w.A_rw.col(0)) - Vec3(-1, -1, 1) / std::sqrt(3.0)).norm(), 1e-15);
  EXPECT_LE((w.A_rw_pinv - reportWheels().A_rw_pinv).cwiseAbs().maxCoeff(), 1e-18);
}

TEST(Loaders, MissingOrInvalidKeysNameTheKey) {
  const Vec3 com = kCom_G;
  for (const std::string key :
       {"actuators/jets/thrust_n", "actuators/jets/isp_s", "actuators/jets/min_impulse_bit_ns",
        "actuators/jets/jet_3/inclination_deg", "actuators/jets/jet_2/position_m"}) {
    MapParamSource src = actuatorSource();
    src.erase(key);
    expectConfigErrorNaming([&] { loadJetSet(ParamReader(src, "actuators"), com); }, key);
  }
  for (const std::string key :
       {"actuators/wheels/max_torque_nm", "actuators/wheels/max_momentum_nms"}) {
    MapParamSource src = actuatorSource();
    src.erase(key);
    expectConfigErrorNaming([&] { loadWheelSet(ParamReader(src, "actuators")); }, key);
  }
  {  // A misspelt axis key: the wheel map exists but "axis" is missing.
    MapParamSource src = actuatorSource();
    src.erase("actuators/wheels/rw_4/axis");
    src.set("actuators/wheels/rw_4/axes", std::vector<double>{-1.0, 1.0, 1.0});
    expectConfigErrorNaming([&] { loadWheelSet(ParamReader(src, "actuators")); },
                            "actuators/wheels/rw_4/axis");
  }
  {
    MapParamSource src = actuatorSource();
    src.set("actuators/jets/thrust_n", -0.005);
    expectConfigErrorNaming([&] { loadJetSet(ParamReader(src, "actuators"), com); },
                            "actuators/jets/thrust_n");
  }
  {  // A fifth jet: exactly four are required.
    MapParamSource src = actuatorSource();
    src.set("actuators/jets/jet_5/position_m", std::vector<double>{-0.15, 0.0, 0.0});
    src.set("actuators/jets/jet_5/inclination_deg", 0.0);
    expectConfigErrorNaming([&] { loadJetSet(ParamReader(src, "actuators"), com); },
                            "actuators/jets");
  }
  {  // Only three wheels.
    MapParamSource src = actuatorSource();
    src.eraseTree("actuators/wheels/rw_2");
    expectConfigErrorNaming([&] { loadWheelSet(ParamReader(src, "actuators")); },
                            "actuators/wheels");
  }
  {  // Coplanar axes from the configuration.
    MapParamSource src = actuatorSource();
    for (int i = 1; i <= 4; ++i) {
      src.set("actuators/wheels/rw_" + std::to_string(i) + "/axis",
              std::vector<double>{1.0, static_cast<double>(i), 0.0});
    }
    expectConfigErrorNaming([&] { loadWheelSet(ParamReader(src, "actuators")); },
                            "actuators/wheels");
  }
  {  // Zero axis.
    MapParamSource src = actuatorSource();
    src.set("actuators/wheels/rw_3/axis", std::vector<double>{0.0, 0.0, 0.0});
    expectConfigErrorNaming([&] { loadWheelSet(ParamReader(src, "actuators")); },
                            "actuators/wheels/rw_3/axis");
  }
}

}  // namespace
}  // namespace adcs
