// Control laws (report section 9, eqs. 34-38, docs/model.md "Control").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/fsw/control_laws.h"

namespace adcs {
namespace {

// Spacecraft inertia, docs/model.md "Spacecraft": diag(1/30, 1/15, 13/150) kg m^2, so
// Ix/Iz = 5/13 and Iy/Iz = 10/13.
Mat3 inertia() { return Vec3(1.0 / 30.0, 1.0 / 15.0, 13.0 / 150.0).asDiagonal(); }
const Vec3 kScale(5.0 / 13.0, 10.0 / 13.0, 1.0);

// A configuration equal to config/control.yaml (report section 9 values).
MapParamSource reportSource() {
  MapParamSource s;
  s.set("control/detumble/coarse_gain_nms", 0.8);
  s.set("control/detumble/coarse_axis_weights", std::vector<double>{1.0, 0.25, 0.0625});
  s.set("control/detumble/coarse_cutoff_rad_s", 0.02);
  s.set("control/detumble/fine_gain_nms", 0.6);
  s.set("control/detumble/fine_axis_weights", std::vector<double>{0.5, 0.5, 1.0});
  s.set("control/detumble/fine_cutoff_rad_s", 0.0007);
  s.set("control/pointing/jets/kp_nm", 0.016);
  s.set("control/pointing/jets/kd_nms", 0.072);
  s.set("control/pointing/jets/max_torque_nm", 1e-2);
  s.set("control/pointing/wheels/kp_nm", 0.0016);
  s.set("control/pointing/wheels/kd_nms", 0.0072);
  s.set("control/pointing/wheels/max_torque_nm", 1e-3);
  s.set("control/pointing/dead_zone_nm", 1e-6);
  return s;
}

ControlParams reportParams() {
  const MapParamSource s = reportSource();
  return loadControlParams(ParamReader(s, "control"));
}

PointingGains jetGains() {
  return makePointingGains(reportParams().pointing, ActuatorConfig::kJets, inertia());
}

// DCM of a frame rotated by +angle about unit axis n relative to the reference frame (the
// transpose of the active rotation; for n = z it is the report's R3(angle)).
Mat3 dcm(double angle_rad, const Vec3& n) {
  return Eigen::AngleAxisd(angle_rad, n.normalized()).toRotationMatrix().transpose();
}

void expectVecNear(const Vec3& a, const Vec3& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a(i), b(i), tol) << "component " << i;
}

TEST(ControlParams, ConfigFileMatchesReport) {
  MapParamSource src;
  loadYamlFile(std::string(ADCS_SOURCE_DIR) + "/config/control.yaml", src);
  const ControlParams p = loadControlParams(ParamReader(src, "control"));
  // Eq. 34: 0.8 [1, 1/4, 1/16]; eq. 36: 0.6 [1/2, 1/2, 1]; cut-offs of section 9.1.
  expectVecNear(p.detumble.k_w1_Nms, Vec3(0.8, 0.2, 0.05), 1e-15);
  expectVecNear(p.detumble.k_w2_Nms, Vec3(0.3, 0.3, 0.6), 1e-15);
  EXPECT_DOUBLE_EQ(p.detumble.coarse_cutoff_rad_s, 0.02);
  EXPECT_DOUBLE_EQ(p.detumble.fine_cutoff_rad_s, 0.0007);
  // Section 9.3 scalar gains and bounds.
  EXPECT_DOUBLE_EQ(p.pointing.jets.kp_Nm, 0.016);
  EXPECT_DOUBLE_EQ(p.pointing.jets.kd_Nms, 0.072);
  EXPECT_DOUBLE_EQ(p.pointing.jets.max_torque_Nm, 1e-2);
  EXPECT_DOUBLE_EQ(p.pointing.wheels.kp_Nm, 0.0016);
  EXPECT_DOUBLE_EQ(p.pointing.wheels.kd_Nms, 0.0072);
  EXPECT_DOUBLE_EQ(p.pointing.wheels.max_torque_Nm, 1e-3);
  EXPECT_DOUBLE_EQ(p.pointing.dead_zone_Nm, 1e-6);
}

TEST(ControlParams, InvalidValuesThrowNamingTheKey) {
  struct Case {
    std::string key;
    MapParamSource::Value value;
  };
  const Case cases[] = {
      {"control/detumble/coarse_gain_nms", -0.8},
      {"control/detumble/coarse_axis_weights", std::vector<double>{1.0, 0.0, 0.0625}},
      {"control/detumble/fine_axis_weights", std::vector<double>{0.5, 0.5}},
      {"control/detumble/fine_cutoff_rad_s", -1e-4},
      {"control/pointing/jets/kp_nm", 0.0},
      {"control/pointing/wheels/kd_nms", -0.0072},
      {"control/pointing/wheels/max_torque_nm", std::string("big")},
      {"control/pointing/dead_zone_nm", -1e-6},
  };
  for (const Case& c : cases) {
    MapParamSource s = reportSource();
    s.set(c.key, c.value);
    try {
      loadControlParams(ParamReader(s, "control"));
      ADD_FAILURE() << c.key << ": no exception";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
  MapParamSource s = reportSource();
  s.erase("control/pointing/jets/kd_nms");
  try {
    loadControlParams(ParamReader(s, "control"));
    ADD_FAILURE() << "missing key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("control/pointing/jets/kd_nms"), std::string::npos);
  }
}

TEST(ControlParams, PointingGainsScaledByInertia) {
  const ControlParams p = reportParams();
  const PointingGains j = makePointingGains(p.pointing, ActuatorConfig::kJets, inertia());
  const PointingGains w = makePointingGains(p.pointing, ActuatorConfig::kWheelsAndJets, inertia());
  // Section 9.3: scalar * [Ix/Iz, Iy/Iz, 1] = scalar * [5/13, 10/13, 1].
  expectVecNear(j.kp_Nm, 0.016 * kScale, 1e-15);
  expectVecNear(j.kd_Nms, 0.072 * kScale, 1e-15);
  expectVecNear(j.max_torque_Nm, 1e-2 * kScale, 1e-15);
  expectVecNear(w.kp_Nm, 0.0016 * kScale, 1e-15);
  expectVecNear(w.kd_Nms, 0.0072 * kScale, 1e-15);
  expectVecNear(w.max_torque_Nm, 1e-3 * kScale, 1e-15);
  EXPECT_DOUBLE_EQ(j.dead_zone_Nm, 1e-6);

  Mat3 bad = inertia();
  bad(2, 2) = 0.0;
  try {
    makePointingGains(p.pointing, ActuatorConfig::kJets, bad);
    ADD_FAILURE() << "zero inertia accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Izz"), std::string::npos) << e.what();
  }
  PointingParams neg = p.pointing;
  neg.wheels.kd_Nms = -1.0;
  try {
    makePointingGains(neg, ActuatorConfig::kWheelsAndJets, inertia());
    ADD_FAILURE() << "negative gain accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pointing/wheels/kd_nms"), std::string::npos);
  }
}

TEST(Detumble, CoarseLawHandComputed) {
  const DetumbleParams d = reportParams().detumble;
  // Eq. 34 by hand: -[0.8 * 0.1, 0.2 * -0.2, 0.05 * 0.3].
  expectVecNear(detumbleCoarseTorque(d, Vec3(0.1, -0.2, 0.3)), Vec3(-0.08, 0.04, -0.015), 1e-15);
}

TEST(Detumble, CoarseCutoff) {
  const DetumbleParams d = reportParams().detumble;
  const Vec3 n = Vec3(2.0, -1.0, 2.0) / 3.0;  // unit vector
  // Section 9.1: off while |w_gyro| < 0.02 rad/s.
  EXPECT_EQ(detumbleCoarseTorque(d, 0.0199 * n), Vec3::Zero());
  const Vec3 w = 0.0201 * n;
  expectVecNear(detumbleCoarseTorque(d, w), -Vec3(0.8, 0.2, 0.05).cwiseProduct(w), 1e-15);
}

TEST(Detumble, FineLawHandComputed) {
  const DetumbleParams d = reportParams().detumble;
  const Vec3 w(0.001, 0.002, -0.002);  // |w| = 0.003 rad/s, above the cut-off
  const Vec3 dist(1e-5, -2e-5, 3e-5);
  // Eq. 36 by hand: -[0.3 * 0.001, 0.3 * 0.002, 0.6 * -0.002] - d.
  const Vec3 expected(-3.1e-4, -5.8e-4, 1.17e-3);
  expectVecNear(detumbleFineTorque(d, w, dist), expected, 1e-15);
  // SAFE rate hold is the phase-2 law (docs/model.md "Control" via the brief).
  expectVecNear(safeRateHoldTorque(d, w, dist), expected, 1e-15);
}

TEST(Detumble, FineCutoffAlsoDropsDisturbanceTerm) {
  const DetumbleParams d = reportParams().detumble;
  const Vec3 n(0.0, 0.6, 0.8);
  const Vec3 dist(1e-5, -2e-5, 3e-5);
  // Section 9.1: off while |w_est| < 0.0007 rad/s, disturbance compensation included.
  EXPECT_EQ(detumbleFineTorque(d, 0.000699 * n, dist), Vec3::Zero());
  EXPECT_EQ(safeRateHoldTorque(d, 0.000699 * n, dist), Vec3::Zero());
  const Vec3 w = 0.000701 * n;
  expectVecNear(detumbleFineTorque(d, w, dist), -Vec3(0.3, 0.3, 0.6).cwiseProduct(w) - dist, 1e-18);
}

TEST(Pointing, ErrorVectorAndAngleOfFiniteRotation) {
  const Vec3 n = Vec3(1.0, -2.0, 2.0) / 3.0;
  const double th = 30.0 * kDegToRad;
  const Mat3 A_e = dcm(th, n);
  // The skew part of a rotation by th about n is sin(th) n (closed form).
  expectVecNear(attitudeErrorVector(A_e), std::sin(th) * n, 1e-15);
  EXPECT_NEAR(rotationAngle(A_e), th, 1e-14);
  EXPECT_NEAR(rotationAngle(dcm(179.0 * kDegToRad, n)), 179.0 * kDegToRad, 1e-12);
  EXPECT_DOUBLE_EQ(rotationAngle(Mat3::Identity()), 0.0);
  // Equals acos(clamp((tr - 1) / 2)) (docs/model.md "Control") on arbitrary rotations.
  for (double deg : {0.5, 10.0, 45.0, 90.0, 135.0, 170.0}) {
    const Mat3 A = dcm(deg * kDegToRad, Vec3(0.3, 0.4, -0.2));
    const double c = std::clamp((A.trace() - 1.0) / 2.0, -1.0, 1.0);
    EXPECT_NEAR(rotationAngle(A), std::acos(c), 1e-12) << deg;
  }
}

TEST(Pointing, HandComputedCase) {
  const PointingGains g = jetGains();
  const double th = 0.01;  // rad, body rotated about z relative to the target
  const Mat3 A_TN = dcm(0.7, Vec3(1.0, 1.0, 0.0));
  const Mat3 A_BN = dcm(th, Vec3::UnitZ()) * A_TN;
  const Vec3 w(0.001, -0.002, 0.003);
  const Vec3 w_T(0.0, 0.0011, 0.0);
  const PointingResult r = pointingTorque(g, A_BN, A_TN, w, w_T);
  const double s = std::sin(th), c = std::cos(th);
  // A_e = R3(th): alpha = [0, 0, sin th]; w_ref_B = R3(th) w_T = [s, c, 0] * 0.0011.
  expectVecNear(r.alpha, Vec3(0.0, 0.0, s), 1e-15);
  expectVecNear(r.omega_ref_B, Vec3(0.0011 * s, 0.0011 * c, 0.0), 1e-17);
  EXPECT_NEAR(r.error_angle_rad, th, 1e-15);
  // Eq. 38 with the row-y fix, gains 0.016 / 0.072 x [5/13, 10/13, 1].
  const Vec3 expected(-0.072 * 5.0 / 13.0 * (0.001 - 0.0011 * s),
                      -0.072 * 10.0 / 13.0 * (-0.002 - 0.0011 * c), -0.016 * s - 0.072 * 0.003);
  expectVecNear(r.T_c_B, expected, 1e-17);
}

TEST(Pointing, RowYUsesOmegaY) {
  // Eq. 38 prints w_z in row y (docs/model.md: typo); aligned attitude, only w_z non-zero.
  const PointingResult r = pointingTorque(jetGains(), Mat3::Identity(), Mat3::Identity(),
                                          Vec3(0, 0, 0.01), Vec3::Zero());
  EXPECT_EQ(r.T_c_B(1), 0.0);
  EXPECT_NEAR(r.T_c_B(2), -0.072 * 0.01, 1e-18);  // -kd_z w_z
}

TEST(Pointing, ZeroTorqueWhenOnTarget) {
  const PointingGains g = jetGains();
  const Mat3 A_TN = dcm(1.2, Vec3(0.2, -0.5, 0.8));
  const Vec3 w_T(0.0, 0.0011, 0.0);
  // Aligned, body rate equal to the target rate: alpha = 0 and w - w_ref = 0 exactly.
  const PointingResult r = pointingTorque(g, A_TN, A_TN, w_T, w_T);
  EXPECT_LT(r.alpha.norm(), 1e-16);
  EXPECT_EQ(r.T_c_B, Vec3::Zero());
  EXPECT_NEAR(r.error_angle_rad, 0.0, 1e-7);
}

TEST(Pointing, RateFeedForwardIsRotatedIntoBody) {
  const PointingGains g = jetGains();
  const Mat3 A_TN = dcm(0.4, Vec3(1.0, 0.0, 1.0));
  const Mat3 A_e = dcm(0.3, Vec3(0.0, 1.0, 1.0));
  const Vec3 w_T(0.002, 0.0011, -0.001);
  // With w_B = A_e w_T the body co-rotates with the target: only the P term remains.
  const PointingResult r = pointingTorque(g, A_e * A_TN, A_TN, A_e * w_T, w_T);
  expectVecNear(r.T_c_B, -g.kp_Nm.cwiseProduct(attitudeErrorVector(A_e)), 1e-17);
}

TEST(Pointing, SmallRotationAboutEachAxisGivesRestoringTorque) {
  const PointingGains g = jetGains();
  const Mat3 A_TN = dcm(2.0, Vec3(-0.3, 0.1, 0.9));
  const double eps = 1e-3;  // rad
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 e = Vec3::Unit(axis);
    const PointingResult r =
        pointingTorque(g, dcm(eps, e) * A_TN, A_TN, Vec3::Zero(), Vec3::Zero());
    // Small angle: alpha = sin(eps) e = eps e (eq. 38 closed form).
    expectVecNear(r.alpha, std::sin(eps) * e, 1e-15);
    // Positive rotation of the body about the axis -> negative torque about it.
    EXPECT_LT(r.T_c_B(axis), 0.0) << axis;
    EXPECT_NEAR(r.T_c_B(axis), -g.kp_Nm(axis) * std::sin(eps), 1e-17);
    for (int other = 0; other < 3; ++other) {
      if (other != axis) {
        EXPECT_NEAR(r.T_c_B(other), 0.0, 1e-17);
      }
    }
  }
}

TEST(Pointing, BoundsRespectedPerComponent) {
  const ControlParams p = reportParams();
  for (ActuatorConfig cfg : {ActuatorConfig::kJets, ActuatorConfig::kWheelsAndJets}) {
    const PointingGains g = makePointingGains(p.pointing, cfg, inertia());
    const double bound = cfg == ActuatorConfig::kJets ? 1e-2 : 1e-3;  // section 9.3
    const PointingResult r = pointingTorque(g, dcm(2.0, Vec3(1, 1, 1)), Mat3::Identity(),
                                            Vec3(0.5, -0.5, 0.5), Vec3::Zero());
    for (int i = 0; i < 3; ++i) {
      // Every component is driven past its bound here, so each sits exactly on it.
      EXPECT_DOUBLE_EQ(std::abs(r.T_c_B(i)), bound * kScale(i)) << i;
    }
  }
}

TEST(Pointing, DeadZone) {
  const PointingGains g = jetGains();
  // Rotation about z only: |T_c| = kp_z sin(th) = 0.016 sin(th); 1e-6 N m at
  // sin(th) = 6.25e-5 (section 9.3 dead zone).
  const Mat3 I = Mat3::Identity();
  EXPECT_EQ(pointingTorque(g, dcm(6.2e-5, Vec3::UnitZ()), I, Vec3::Zero(), Vec3::Zero()).T_c_B,
            Vec3::Zero());
  const PointingResult r =
      pointingTorque(g, dcm(6.3e-5, Vec3::UnitZ()), I, Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR(r.T_c_B(2), -0.016 * std::sin(6.3e-5), 1e-20);
}

// Rigid body (Euler equations) plus attitude kinematics dA/dt = -[w x] A, integrated with
// RK4; the controller runs at 10 Hz with zero-order hold, as in the flight software.
struct RigidBody {
  Mat3 A_BN;
  Vec3 w_B;
};

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return m;
}

void rk4Step(RigidBody& s, const Vec3& T_B, double dt) {
  const Mat3 I = inertia();
  const Mat3 I_inv = I.inverse();
  auto wdot = [&](const Vec3& w) -> Vec3 { return I_inv * (T_B - w.cross(I * w)); };
  auto adot = [](const Mat3& A, const Vec3& w) -> Mat3 { return -skew(w) * A; };
  const Vec3 k1w = wdot(s.w_B);
  const Mat3 k1a = adot(s.A_BN, s.w_B);
  const Vec3 k2w = wdot(s.w_B + 0.5 * dt * k1w);
  const Mat3 k2a = adot(s.A_BN + 0.5 * dt * k1a, s.w_B + 0.5 * dt * k1w);
  const Vec3 k3w = wdot(s.w_B + 0.5 * dt * k2w);
  const Mat3 k3a = adot(s.A_BN + 0.5 * dt * k2a, s.w_B + 0.5 * dt * k2w);
  const Vec3 k4w = wdot(s.w_B + dt * k3w);
  const Mat3 k4a = adot(s.A_BN + dt * k3a, s.w_B + dt * k3w);
  s.w_B += dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
  s.A_BN += dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
  const Eigen::JacobiSVD<Mat3> svd(s.A_BN, Eigen::ComputeFullU | Eigen::ComputeFullV);
  s.A_BN = svd.matrixU() * svd.matrixV().transpose();
}

struct LoopResult {
  double final_error_rad;
  double max_error_last_half_rad;
  bool bound_ok;
  bool saturated;
};

// Closed loop on a target rotating at rate w_T (TARGET axes, about target y).
LoopResult closedLoop(double initial_error_rad, double target_rate_rad_s, double duration_s) {
  const PointingGains g = jetGains();
  const Mat3 A_TN0 = dcm(0.9, Vec3(0.4, -0.7, 0.2));
  const Vec3 w_T(0.0, target_rate_rad_s, 0.0);
  RigidBody s{dcm(initial_error_rad, Vec3(1.0, 2.0, 3.0)) * A_TN0, Vec3::Zero()};
  s.w_B = s.A_BN * A_TN0.transpose() * w_T;
  const double control_dt = 0.1, sub_dt = 0.02;
  LoopResult out{0.0, 0.0, true, false};
  const int ticks = static_cast<int>(std::lround(duration_s / control_dt));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * control_dt;
    const Mat3 A_TN = dcm(target_rate_rad_s * t, Vec3::UnitY()) * A_TN0;  // exact target
    const PointingResult r = pointingTorque(g, s.A_BN, A_TN, s.w_B, w_T);
    for (int i = 0; i < 3; ++i) {
      if (std::abs(r.T_c_B(i)) > g.max_torque_Nm(i) * (1.0 + 1e-12)) out.bound_ok = false;
      if (std::abs(r.T_c_B(i)) >= g.max_torque_Nm(i) * (1.0 - 1e-12)) out.saturated = true;
    }
    if (k >= ticks / 2)
      out.max_error_last_half_rad = std::max(out.max_error_last_half_rad, r.error_angle_rad);
    out.final_error_rad = r.error_angle_rad;
    for (int j = 0; j < 5; ++j) rk4Step(s, r.T_c_B, sub_dt);
  }
  return out;
}

TEST(Pointing, ClosedLoopConvergesFrom30Degrees) {
  // Fixed target, 30 deg initial error: per-axis natural frequency sqrt(0.016 / Iz) =
  // 0.43 rad/s, damping 0.97 (kp_i / I_i and kd_i / I_i are axis independent), so the
  // error decays in tens of seconds; below 0.1 deg by the end of the second minute.
  const LoopResult r = closedLoop(30.0 * kDegToRad, 0.0, 240.0);
  EXPECT_TRUE(r.bound_ok);
  EXPECT_LT(r.max_error_last_half_rad, 0.1 * kDegToRad);
  EXPECT_LT(r.final_error_rad, 0.01 * kDegToRad);
}

TEST(Pointing, ClosedLoopTracksRotatingTargetFromLargeError) {
  // LVLH-like target rotating at 0.0011 rad/s about its y axis (a principal axis: no torque
  // is needed once aligned), 90 deg initial error: |alpha| = 1 and the z component of the
  // unit axis [1, 2, 3] / sqrt(14) is 0.80, so kp_z alpha_z = 0.0128 > 0.01: the bound is
  // active at the start.
  const LoopResult r = closedLoop(90.0 * kDegToRad, 0.0011, 400.0);
  EXPECT_TRUE(r.saturated);
  EXPECT_TRUE(r.bound_ok);
  EXPECT_LT(r.max_error_last_half_rad, 0.1 * kDegToRad);
}

}  // namespace
}  // namespace adcs
