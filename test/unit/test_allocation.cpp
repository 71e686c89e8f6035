// Unit tests of the flight-software torque allocation (jet selection, wheel commands,
// desaturation, delivered torque).
#include <gtest/gtest.h>

#include <bitset>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/random.h"
#include "cubesat_adcs/core/fsw/allocator.h"

namespace adcs {
namespace {

constexpr std::uint64_t kSeed = 20240922;
// Report tables 6-8, table 7 geometry, docs/model.md "Spacecraft" CoM and inertia.
constexpr double kThrust_N = 0.005;
constexpr double kIsp_s = 150.0;
constexpr double kMaxTorque_Nm = 0.0032;
constexpr double kMaxMomentum_Nms = 0.020;
constexpr double kDt_s = 0.1;  // control tick (docs/model.md "Actuators")

std::array<double, 4> inclinationsRad(double d1, double d2, double d3, double d4) {
  return {d1 * kDegToRad, d2 * kDegToRad, d3 * kDegToRad, d4 * kDegToRad};
}

const std::array<Vec3, 4> kJetPositions_G = {Vec3(-0.15, -0.05, -0.025), Vec3(-0.15, 0.05, -0.025),
                                             Vec3(-0.15, 0.05, 0.025), Vec3(-0.15, -0.05, 0.025)};
const Vec3 kCom_G(0.015, 0.015, 0.015);

JetSet reportJets() {
  return makeJetSet(kThrust_N, kIsp_s, 1.7e-4, kJetPositions_G,
                    inclinationsRad(-25.0, -155.0, 155.0, 25.0), kCom_G);
}

WheelSet reportWheels() {
  return makeWheelSet({Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(1, 1, 1), Vec3(-1, 1, 1)},
                      kMaxTorque_Nm, kMaxMomentum_Nms);
}

Mat3 reportInertia() { return Vec3(1.0 / 30.0, 1.0 / 15.0, 13.0 / 150.0).asDiagonal(); }

// docs/model.md "Actuators" / config/allocation.yaml defaults.
AllocationParams defaultParams() {
  AllocationParams p;
  p.desaturation_tau_s = 5.0;
  p.wheel_probe_torque_Nm = 0.0;  // the probe off: the commands below are eq. (14)'s alone
  p.wheel_probe_period_s = 2.0;
  p.null_floor_fraction = 0.01;
  p.null_bleed_fraction_per_tick = 0.005;
  return p;
}

Allocator reportAllocator() {
  return Allocator(reportJets(), reportWheels(), reportInertia(), defaultParams());
}

Vec4 maskVector(unsigned mask) {
  Vec4 u;
  for (int j = 0; j < 4; ++j) u(j) = ((mask >> j) & 1U) ? 1.0 : 0.0;
  return u;
}

Vec3 randomUnit(NormalSource& rng) {
  return Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
}

// Log-uniform magnitude in [lo, hi].
double logUniform(NormalSource& rng, double lo, double hi) {
  return lo * std::pow(hi / lo, rng.uniform());
}

Vec4 uniformVec4(NormalSource& rng, double bound) {
  Vec4 v;
  for (int i = 0; i < 4; ++i) v(i) = bound * (2.0 * rng.uniform() - 1.0);
  return v;
}

// Right-hand side of the truth dynamics I w_dot (docs/model.md "Actuators").
Vec3 truthRhs(const Mat3& I, const WheelSet& wheels, const Vec3& w, const Vec4& h,
              const Vec4& h_dot, const Vec3& T_jets, const Vec3& T_ext) {
  return T_ext + T_jets - w.cross(I * w + wheels.A_rw * h) - wheels.A_rw * h_dot;
}

std::string scientific(double x) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(3) << x;
  return os.str();
}

// Sum of the magnitudes of the terms of truthRhs: the scale of its round-off.
double termScale(const Mat3& I, const WheelSet& wheels, const Vec3& w, const Vec4& h,
                 const Vec4& h_dot, const Vec3& T_jets, const Vec3& T_ext) {
  return T_ext.norm() + T_jets.norm() + w.cross(I * w).norm() + w.cross(wheels.A_rw * h).norm() +
         (wheels.A_rw * h_dot).norm();
}

TEST(JetSelection, ChoiceIsTheBruteForceMinimiser) {
  const JetSet jets = reportJets();
  const JetSelector selector(jets);
  NormalSource rng(makeGenerator(kSeed, "test_allocation/brute_force"));
  double max_norm = 0.0;
  for (unsigned m = 0; m < 16; ++m)
    max_norm = std::max(max_norm, (jets.torque_B * maskVector(m)).norm());
  int exact_minimum = 0;
  constexpr int kSamples = 5000;
  for (int k = 0; k < kSamples; ++k) {
    // Requests from 1e-6 to 1e-2 N m: from well inside to far outside the jet authority.
    const Vec3 T_c = logUniform(rng, 1e-6, 1e-2) * randomUnit(rng);
    double best = INFINITY;
    for (unsigned m = 0; m < 16; ++m) {
      best = std::min(best, (T_c - jets.torque_B * maskVector(m)).norm());
    }
    const JetSelection s = selector.select(T_c);
    const Vec3 delivered = jets.torque_B * maskVector(s.mask);
    const double residual = (T_c - delivered).norm();
    const double tie = kJetTieRelativeTolerance * (T_c.norm() + max_norm);
    ASSERT_LE(residual, best + tie) << "sample " << k;
    if (residual == best) ++exact_minimum;
    // No combination with fewer jets reaches the minimum (tie-break rule).
    for (unsigned m = 0; m < 16; ++m) {
      if (static_cast<int>(std::bitset<4>(m).count()) < s.count) {
        ASSERT_GT((T_c - jets.torque_B * maskVector(m)).norm(), best + tie) << "sample " << k;
      }
    }
    ASSERT_LE((s.torque_B - delivered).norm(), 1e-18);
    ASSERT_NEAR(s.residual_Nm, residual, 1e-18);
    ASSERT_EQ(s.count, static_cast<int>(std::bitset<4>(s.mask).count()));
    for (int j = 0; j < 4; ++j) ASSERT_EQ(s.on[j], ((s.mask >> j) & 1U) != 0);
  }
  // Round-off aside, the selector's residual is the brute-force minimum itself.
  EXPECT_GE(exact_minimum, kSamples * 99 / 100);
  const JetSelection free_fn = selectJets(jets, Vec3(1e-4, -2e-4, 3e-4));
  EXPECT_EQ(free_fn.mask, selector.select(Vec3(1e-4, -2e-4, 3e-4)).mask);
}

TEST(JetSelection, ZeroRequestKeepsAllJetsOff) {
  // Table 7 is symmetric: all four jets give an exact zero couple (test_actuators), so
  // T_c = 0 ties "all off" with "all on"; the tie goes to fewer jets.
  const JetSet jets = reportJets();
  const JetSelector selector(jets);
  ASSERT_LE(selector.combinationTorque_B(15).norm(), 1e-18);
  const JetSelection s = selector.select(Vec3::Zero());
  EXPECT_EQ(s.mask, 0u);
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.torque_B, Vec3::Zero());
  // Any request the empty set answers best is not answered by opening all four jets.
  EXPECT_EQ(selector.select(Vec3(1e-7, -1e-7, 2e-7)).mask, 0u);
}

TEST(JetSelection, TiesGoToFewerJetsThenLowestMask) {
  // Jet 2 duplicates jet 1, and jet 3 sits at jet 1's nozzle thrusting the opposite way
  // (delta + 180 deg), so T2 = T1 and T3 = -T1. For T_c = T1 the zero-residual masks are
  // {1}, {2} and {1,2,3}: fewest jets, then lowest mask, gives {1}.
  const std::array<Vec3, 4> pos = {kJetPositions_G[0], kJetPositions_G[0], kJetPositions_G[0],
                                   kJetPositions_G[3]};
  const JetSet jets = makeJetSet(kThrust_N, kIsp_s, 1.7e-4, pos,
                                 inclinationsRad(-25.0, -25.0, 155.0, 25.0), kCom_G);
  const JetSelector selector(jets);
  const Vec3 T1 = jets.torque_B.col(0);
  ASSERT_EQ((T1 - selector.combinationTorque_B(2)).norm(), 0.0);
  ASSERT_LE((T1 - selector.combinationTorque_B(7)).norm(), 1e-18);
  const JetSelection s = selector.select(T1);
  EXPECT_EQ(s.mask, 1u);
  EXPECT_EQ(s.count, 1);
}

TEST(JetSelection, TieToleranceIsSmall) {
  // Jet 2 is jet 1 tilted by a tiny angle. A torque difference far below the tie
  // tolerance (~1e-12 N m here) is a tie (lowest mask wins); a larger one is not.
  for (const double tilt_deg : {1e-12, 1e-4}) {
    const std::array<Vec3, 4> pos = {kJetPositions_G[0], kJetPositions_G[0], kJetPositions_G[2],
                                     kJetPositions_G[3]};
    const JetSet jets = makeJetSet(kThrust_N, kIsp_s, 1.7e-4, pos,
                                   inclinationsRad(-25.0, -25.0 + tilt_deg, 155.0, 25.0), kCom_G);
    const JetSelector selector(jets);
    const Vec3 T2 = jets.torque_B.col(1);
    const double diff = (T2 - Vec3(jets.torque_B.col(0))).norm();
    const JetSelection s = selector.select(T2);
    if (tilt_deg < 1e-6) {
      ASSERT_LT(diff, 1e-15);
      EXPECT_EQ(s.mask, 1u) << "difference " << diff << " N m is a tie";
    } else {
      ASSERT_GT(diff, 1e-10);
      EXPECT_EQ(s.mask, 2u) << "difference " << diff << " N m is not a tie";
    }
  }
}

TEST(Allocator, JetsConfigDeliversTthrUAndNeverCommandsWheels) {
  Allocator alloc = reportAllocator();
  const JetSet& jets = alloc.jets();
  const WheelSet& wheels = alloc.wheels();
  NormalSource rng(makeGenerator(kSeed, "test_allocation/jets_config"));
  const double flow = 0.005 / (150.0 * 9.80665);  // F / (Isp g0), docs/model.md "Actuators"
  int fired = 0;
  for (int k = 0; k < 2000; ++k) {
    AllocatorInput in;
    in.config = ActuatorConfig::kJets;
    in.desaturating = (k % 2) == 1;
    in.T_c_B = logUniform(rng, 1e-6, 1e-2) * randomUnit(rng);
    in.omega_BN_B = logUniform(rng, 1e-5, 0.3) * randomUnit(rng);
    in.h_rw_Nms = uniformVec4(rng, kMaxMomentum_Nms);
    in.dt_s = kDt_s;
    const AllocatorOutput out = alloc.allocate(in);
    ASSERT_EQ(out.h_dot_rw_Nm, Vec4::Zero());
    unsigned mask = 0;
    for (int j = 0; j < 4; ++j) mask |= out.jet_on[j] ? (1U << j) : 0U;
    ASSERT_EQ(mask, alloc.jetSelector().select(in.T_c_B).mask);
    ASSERT_EQ(out.jets_open, static_cast<int>(std::bitset<4>(mask).count()));
    ASSERT_LE((out.T_jets_B - jets.torque_B * maskVector(mask)).norm(), 1e-18);
    ASSERT_EQ(out.T_jets_request_B, in.T_c_B);
    // T_p = T_jets - A h_dot - w x A h with h_dot = 0.
    const Vec3 T_p = out.T_jets_B - in.omega_BN_B.cross(wheels.A_rw * in.h_rw_Nms);
    ASSERT_LE((out.T_p_B - T_p).norm(), 1e-18);
    ASSERT_NEAR(out.propellant_rate_kg_s, out.jets_open * flow, 1e-20);
    fired += out.jets_open > 0 ? 1 : 0;
  }
  EXPECT_GT(fired, 1000);
}

TEST(Allocator, PropellantForAnOnTime) {
  Allocator alloc = reportAllocator();
  // Request exactly the torque of jets 1 and 2: two jets open every tick.
  AllocatorInput in;
  in.config = ActuatorConfig::kJets;
  in.T_c_B = alloc.jetSelector().combinationTorque_B(3);
  in.dt_s = kDt_s;
  double mass_kg = 0.0;
  constexpr int kTicks = 100;  // 10 s on-time
  for (int k = 0; k < kTicks; ++k) mass_kg += alloc.allocate(in).propellant_rate_kg_s * in.dt_s;
  ASSERT_EQ(alloc.allocate(in).jets_open, 2);
  // 2 jets x 10 s x F / (Isp g0) (docs/model.md "Actuators") = 6.79810e-5 kg.
  EXPECT_NEAR(mass_kg, 2.0 * 10.0 * 0.005 / (150.0 * 9.80665), 1e-18);
  EXPECT_NEAR(mass_kg, 6.7981e-5, 1e-9);
}

TEST(Allocator, WheelRatesRespectTorqueLimitForHugeRequests) {
  Allocator alloc = reportAllocator();
  NormalSource rng(makeGenerator(kSeed, "test_allocation/huge"));
  int at_limit = 0;
  for (int k = 0; k < 2000; ++k) {
    AllocatorInput in;
    in.config = ActuatorConfig::kWheelsAndJets;
    in.T_c_B = logUniform(rng, 1e-2, 1e3) * randomUnit(rng);
    in.omega_BN_B = logUniform(rng, 1e-5, 0.3) * randomUnit(rng);
    in.h_rw_Nms = uniformVec4(rng, 0.5 * kMaxMomentum_Nms);
    in.dt_s = kDt_s;
    const AllocatorOutput out = alloc.allocate(in);
    ASSERT_LE(out.h_dot_rw_Nm.cwiseAbs().maxCoeff(), kMaxTorque_Nm) << "sample " << k;
    at_limit += out.h_dot_rw_Nm.cwiseAbs().maxCoeff() == kMaxTorque_Nm ? 1 : 0;
  }
  EXPECT_EQ(at_limit, 2000);  // every request saturates at least one wheel
}

TEST(Allocator, MomentumLimitRespected) {
  Allocator alloc = reportAllocator();
  const WheelSet& wheels = alloc.wheels();
  NormalSource rng(makeGenerator(kSeed, "test_allocation/momentum"));
  int reduced = 0;
  for (int k = 0; k < 2000; ++k) {
    AllocatorInput in;
    in.config = ActuatorConfig::kWheelsAndJets;
    in.T_c_B = logUniform(rng, 1e-4, 1.0) * randomUnit(rng);
    in.omega_BN_B = logUniform(rng, 1e-5, 0.1) * randomUnit(rng);
    // Momenta within 1e-4 N m s of the limit: one tick at full torque crosses it.
    for (int i = 0; i < 4; ++i) {
      in.h_rw_Nms(i) =
          (rng.uniform() < 0.5 ? -1.0 : 1.0) * (kMaxMomentum_Nms - 1e-4 * rng.uniform());
    }
    in.dt_s = kDt_s;
    const AllocatorOutput out = alloc.allocate(in);
    const Vec4 h_next = in.h_rw_Nms + out.h_dot_rw_Nm * in.dt_s;
    ASSERT_LE(h_next.cwiseAbs().maxCoeff(), kMaxMomentum_Nms * (1.0 + 1e-12)) << "sample " << k;
    ASSERT_LE(out.h_dot_rw_Nm.cwiseAbs().maxCoeff(), kMaxTorque_Nm);
    reduced += h_next.cwiseAbs().maxCoeff() > kMaxMomentum_Nms * (1.0 - 1e-12) ? 1 : 0;
  }
  EXPECT_GT(reduced, 1000);  // the limit was active in most samples

  // Hand cases for one wheel (dt = 0.1 s, limits 3.2 mN m, 20 mN m s):
  const Vec4 h(0.0199, 0.021, 0.021, -0.0199);
  const Vec4 cmd(0.0032, 0.001, -0.001, -0.01);
  const Vec4 lim = limitWheelRates(cmd, h, wheels, kDt_s);
  EXPECT_NEAR(lim(0), (0.020 - 0.0199) / 0.1, 1e-15);   // lands on the limit
  EXPECT_EQ(lim(1), 0.0);                               // beyond the limit: no further
  EXPECT_EQ(lim(2), -0.001);                            // beyond, moving back: unchanged
  EXPECT_NEAR(lim(3), (-0.020 + 0.0199) / 0.1, 1e-15);  // torque clamp, then the limit
  // Negative side: beyond -h_max moving back is unchanged, pushing further is stopped;
  // wheels far from the limit only see the torque clamp.
  const Vec4 lim2 = limitWheelRates(Vec4(0.001, -0.002, 0.05, -0.05),
                                    Vec4(-0.021, -0.021, 0.0, 0.0), wheels, kDt_s);
  EXPECT_EQ(lim2, Vec4(0.001, 0.0, kMaxTorque_Nm, -kMaxTorque_Nm));
  EXPECT_THROW(limitWheelRates(cmd, h, wheels, 0.0), std::invalid_argument);
}

TEST(Allocator, Eq14CancelsGyroscopicTerms) {
  // Without saturation, substituting h_dot of eq. (14) into the truth dynamics gives
  // I w_dot = T_c + T_ext (docs/model.md "Actuators"), and T_p = T_c + w x I w.
  Allocator alloc = reportAllocator();
  const WheelSet& wheels = alloc.wheels();
  const Mat3 I = reportInertia();
  NormalSource rng(makeGenerator(kSeed, "test_allocation/eq14"));
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    AllocatorInput in;
    in.config = ActuatorConfig::kWheelsAndJets;
    in.T_c_B = logUniform(rng, 1e-7, 1e-3) * randomUnit(rng);
    in.omega_BN_B = logUniform(rng, 1e-5, 0.02) * randomUnit(rng);
    in.h_rw_Nms = uniformVec4(rng, 0.5 * kMaxMomentum_Nms);
    in.dt_s = kDt_s;
    const Vec3 T_ext = logUniform(rng, 1e-9, 1e-5) * randomUnit(rng);
    const Vec3& w = in.omega_BN_B;
    const Vec3 gyro = w.cross(I * w) + w.cross(wheels.A_rw * in.h_rw_Nms);
    const Vec4 unclamped = -wheels.A_rw_pinv * (in.T_c_B + gyro);
    // Precondition: neither the torque nor the momentum limit is active.
    ASSERT_LT(unclamped.cwiseAbs().maxCoeff(), kMaxTorque_Nm) << "sample " << k;
    ASSERT_LT((in.h_rw_Nms + unclamped * in.dt_s).cwiseAbs().maxCoeff(), kMaxMomentum_Nms);
    const AllocatorOutput out = alloc.allocate(in);
    ASSERT_LE((out.h_dot_rw_Nm - unclamped).norm(), 1e-15 * unclamped.norm());
    ASSERT_EQ(out.jets_open, 0);
    const Vec3 rhs = truthRhs(I, wheels, w, in.h_rw_Nms, out.h_dot_rw_Nm, out.T_jets_B, T_ext);
    const double scale = termScale(I, wheels, w, in.h_rw_Nms, out.h_dot_rw_Nm, out.T_jets_B, T_ext);
    const double rel = (rhs - (in.T_c_B + T_ext)).norm() / scale;
    worst = std::max(worst, rel);
    ASSERT_LE(rel, 1e-15) << "sample " << k;
    ASSERT_LE((out.T_p_B - (in.T_c_B + w.cross(I * w))).norm() / scale, 1e-15);
  }
  RecordProperty("worst_relative_error", scientific(worst));
}

TEST(Allocator, DeliveredTorqueMatchesTruthInEveryMode) {
  // Definition of T_p: truth I w_dot = -w x I w + T_p + T_ext for the same w, h.
  Allocator alloc = reportAllocator();
  const Mat3 I = reportInertia();
  NormalSource rng(makeGenerator(kSeed, "test_allocation/tp"));
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    AllocatorInput in;
    in.config = (k % 3 == 0) ? ActuatorConfig::kJets : ActuatorConfig::kWheelsAndJets;
    in.desaturating = (k % 3 == 2);
    in.T_c_B = logUniform(rng, 1e-7, 1e-1) * randomUnit(rng);
    in.omega_BN_B = logUniform(rng, 1e-5, 0.3) * randomUnit(rng);
    in.h_rw_Nms = uniformVec4(rng, kMaxMomentum_Nms);
    in.dt_s = kDt_s;
    const Vec3 T_ext = logUniform(rng, 1e-9, 1e-5) * randomUnit(rng);
    const AllocatorOutput out = alloc.allocate(in);
    const Vec3& w = in.omega_BN_B;
    const Vec3 rhs =
        truthRhs(I, alloc.wheels(), w, in.h_rw_Nms, out.h_dot_rw_Nm, out.T_jets_B, T_ext);
    const Vec3 eso = -w.cross(I * w) + out.T_p_B + T_ext;
    const double scale =
        termScale(I, alloc.wheels(), w, in.h_rw_Nms, out.h_dot_rw_Nm, out.T_jets_B, T_ext);
    const double rel = (rhs - eso).norm() / scale;
    worst = std::max(worst, rel);
    // Five summed terms, each a product or cross product: a few ulps (2e-15 ~ 9 eps).
    ASSERT_LE(rel, 2e-15) << "sample " << k;
  }
  RecordProperty("worst_relative_error", scientific(worst));
}

TEST(Allocator, DesaturationChoosesTheJetsThenTheWheelsAbsorbThem) {
  Allocator alloc = reportAllocator();
  const WheelSet& wheels = alloc.wheels();
  const JetSet& jets = alloc.jets();
  AllocatorInput in;
  in.config = ActuatorConfig::kWheelsAndJets;
  in.desaturating = true;
  in.T_c_B = Vec3(2e-5, -1e-5, 3e-5);
  in.omega_BN_B = Vec3(1e-3, -2e-3, 5e-4);
  in.dt_s = kDt_s;
  in.h_rw_Nms = Vec4(0.01, -0.005, 0.002, -0.008);
  const AllocatorOutput out = alloc.allocate(in);
  // docs/model.md "Actuators": the jets fire the combination that leaves the least stored
  // momentum |A h + T dt| while removing at least half of its impulse (desaturationPulse);
  // checked here against a brute-force search over the 16 combinations ...
  const Vec3 Ah = wheels.A_rw * in.h_rw_Nms;
  double best = Ah.norm();
  Vec3 best_T = Vec3::Zero();
  for (unsigned m = 1; m < 16; ++m) {
    const Vec3 T = jets.torque_B * maskVector(m);
    const double left = (Ah + T * kDt_s).norm();
    if (Ah.norm() - left >= 0.5 * (T * kDt_s).norm() && left < best) {
      best = left;
      best_T = T;
    }
  }
  EXPECT_LE((out.T_jets_B - best_T).norm(), 1e-18);
  EXPECT_LT((Ah + out.T_jets_B * kDt_s).norm(), Ah.norm());
  EXPECT_GT(out.jets_open, 0);
  // ... then the wheels absorb exactly what they deliver: A h_dot = T_jets - T_c - w x I w
  // - w x A h (the null-space bleed adds nothing to A h_dot), so the body sees T_c exactly
  // (here no wheel is at a limit).
  const Vec3& w = in.omega_BN_B;
  const Vec3 Ahdot = wheels.A_rw * out.h_dot_rw_Nm;
  const Vec3 expected = out.T_jets_B - in.T_c_B - w.cross(reportInertia() * w) - w.cross(Ah);
  EXPECT_LE((Ahdot - expected).norm(), 1e-17);
  const Vec3 body = out.T_jets_B - Ahdot - w.cross(Ah) - w.cross(reportInertia() * w);
  EXPECT_LE((body - in.T_c_B).norm(), 1e-17);
  // Eq. (16) with the gyroscopic coupling of the stored momentum: T_p = T_c + w x I w.
  const Vec3 T_p = out.T_jets_B - Ahdot - w.cross(Ah);
  EXPECT_LE((out.T_p_B - T_p).norm(), 1e-18);
  EXPECT_NEAR(out.propellant_rate_kg_s, out.jets_open * jets.massFlowPerJet_kg_s(), 1e-20);
}

// Closed loop over the wheels alone (body held, w = 0): the stored momentum A h leaves
// through the jets down to the pulse quantum (momentumAtPulseQuantum), the four wheels'
// null-space momentum bleeds away too, and momenta far below what one jet pair delivers in
// a tick are still removed, by pulses.
TEST(Allocator, DesaturationRemovesTheStoredMomentum) {
  const Vec4 n = Vec4(1.0, -1.0, 1.0, -1.0) / 2.0;  // null vector of the pyramid: A n = 0
  const std::vector<Vec4> starts = {Vec4(0.01, -0.008, 0.006, -0.004), Vec4(0.016, 0.0, 0.0, 0.0),
                                    Vec4(2e-5, 0.0, -2e-5, 0.0),
                                    Vec4(0.004, 0.0, 0.0, 0.0) + 3e-3 * n};
  for (const Vec4& h0 : starts) {
    Allocator alloc = reportAllocator();
    const WheelSet& wheels = alloc.wheels();
    AllocatorInput in;
    in.config = ActuatorConfig::kWheelsAndJets;
    in.desaturating = true;
    in.dt_s = kDt_s;
    in.h_rw_Nms = h0;
    const double start = (wheels.A_rw * h0).norm();
    int pulses = 0, ticks = 0;
    while (!momentumAtPulseQuantum(wheels.A_rw * in.h_rw_Nms, alloc.jetSelector(), kDt_s) &&
           ticks < 12000) {
      const AllocatorOutput out = alloc.allocate(in);
      // The body sees T_c = 0: every jet torque goes into the wheels.
      ASSERT_LE((out.T_jets_B - wheels.A_rw * out.h_dot_rw_Nm).norm(), 1e-15) << ticks;
      pulses += out.jets_open > 0 ? 1 : 0;
      in.h_rw_Nms += out.h_dot_rw_Nm * in.dt_s;
      ++ticks;
    }
    const double left = (wheels.A_rw * in.h_rw_Nms).norm();
    // What the jets cannot reduce any more: less than the smallest single-jet tick impulse
    // min_j |T_thr_j| dt (8.25e-5 N m s for the report's jets), the quantum of the tick.
    double quantum = INFINITY;
    for (int j = 0; j < 4; ++j) quantum = std::min(quantum, alloc.jets().torque_B.col(j).norm());
    quantum *= kDt_s;
    EXPECT_LT(ticks, 12000) << "not removed within 1200 s from " << h0.transpose();
    EXPECT_TRUE(left <= 0.1 * start || left < quantum)
        << h0.transpose() << ": " << start << " -> " << left << " N m s";
    if (start > 1e-4) {
      EXPECT_GT(pulses, 0);
    }
    RecordProperty("ticks_" + std::to_string(static_cast<int>(1e6 * start)), ticks);
  }
  // The null-space momentum alone never reaches the body: it bleeds with tau_d = 5 s and
  // fires no jet (its A h is zero).
  Allocator alloc = reportAllocator();
  AllocatorInput in;
  in.config = ActuatorConfig::kWheelsAndJets;
  in.desaturating = true;
  in.dt_s = kDt_s;
  in.h_rw_Nms = 3e-3 * n;
  for (int k = 0; k < 100; ++k) {
    const AllocatorOutput out = alloc.allocate(in);
    ASSERT_EQ(out.jets_open, 0);
    in.h_rw_Nms += out.h_dot_rw_Nm * in.dt_s;
  }
  // 10 s = 2 tau_d: (1 - dt / tau_d)^100 = 0.98^100 = 0.1326.
  EXPECT_NEAR(in.h_rw_Nms.norm() / (3e-3 * n).norm(), std::pow(0.98, 100), 1e-9);
}

// A momentum a tick's request cannot reach (|T_req| far below half a jet pair's torque:
// 1e-5 N m s about x gives 2e-6 N m against the +-1.53e-5 N m of pairs {1,3}/{2,4}) is still
// removed: the undelivered impulse accumulates until a pulse fires.
TEST(Allocator, SmallMomentaArePulsedAway) {
  Allocator alloc = reportAllocator();
  const WheelSet& wheels = alloc.wheels();
  AllocatorInput in;
  in.config = ActuatorConfig::kWheelsAndJets;
  in.desaturating = true;
  in.dt_s = kDt_s;
  in.h_rw_Nms = wheels.A_rw_pinv * Vec3(1e-5, 0.0, 0.0);
  int pulses = 0;
  for (int k = 0; k < 200; ++k) {
    const AllocatorOutput out = alloc.allocate(in);
    pulses += out.jets_open > 0 ? 1 : 0;
    in.h_rw_Nms += out.h_dot_rw_Nm * in.dt_s;
  }
  EXPECT_GT(pulses, 0);
  // Pairs give 1.53e-6 N m s about x per tick: within one such pulse of zero.
  EXPECT_LT(std::abs((wheels.A_rw * in.h_rw_Nms).x()), 1.6e-6);
}

TEST(Allocator, WheelsConfigFiresJetsOnlyWhileDesaturating) {
  Allocator alloc = reportAllocator();
  NormalSource rng(makeGenerator(kSeed, "test_allocation/wheels_config"));
  int fired_desat = 0;
  for (int k = 0; k < 2000; ++k) {
    AllocatorInput in;
    in.config = ActuatorConfig::kWheelsAndJets;
    in.desaturating = (k % 2) == 1;
    in.T_c_B = logUniform(rng, 1e-6, 1e-1) * randomUnit(rng);
    in.omega_BN_B = logUniform(rng, 1e-5, 0.3) * randomUnit(rng);
    in.h_rw_Nms = uniformVec4(rng, kMaxMomentum_Nms);
    in.dt_s = kDt_s;
    const AllocatorOutput out = alloc.allocate(in);
    if (!in.desaturating) {
      ASSERT_EQ(out.jets_open, 0);
      for (bool on : out.jet_on) ASSERT_FALSE(on);
      ASSERT_EQ(out.T_jets_B, Vec3::Zero());
      ASSERT_EQ(out.propellant_rate_kg_s, 0.0);
    } else {
      fired_desat += out.jets_open > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(fired_desat, 500);
}

TEST(Allocator, WheelMomentumHigh) {
  const WheelSet wheels = reportWheels();
  // docs/model.md: 80 % of 0.020 N m s = 0.016 N m s; strictly greater triggers.
  EXPECT_FALSE(wheelMomentumHigh(Vec4(0.016, -0.016, 0.0, 0.01), wheels, 0.8));
  EXPECT_TRUE(wheelMomentumHigh(Vec4(0.0, 0.0, 0.01601, 0.0), wheels, 0.8));
  EXPECT_TRUE(wheelMomentumHigh(Vec4(0.0, -0.0161, 0.0, 0.0), wheels, 0.8));
  EXPECT_FALSE(wheelMomentumHigh(Vec4::Zero(), wheels, 0.8));
}

TEST(Allocator, ActuatorConfigNames) {
  EXPECT_EQ(parseActuatorConfig("jets"), ActuatorConfig::kJets);
  EXPECT_EQ(parseActuatorConfig("wheels_and_jets"), ActuatorConfig::kWheelsAndJets);
  EXPECT_EQ(toString(ActuatorConfig::kWheelsAndJets), "wheels_and_jets");
  EXPECT_EQ(toString(ActuatorConfig::kJets), "jets");
  EXPECT_THROW(parseActuatorConfig("wheels"), std::invalid_argument);
}

TEST(Allocator, InvalidInputsThrow) {
  Allocator alloc = reportAllocator();
  AllocatorInput in;
  in.dt_s = 0.0;
  EXPECT_THROW(alloc.allocate(in), std::invalid_argument);
  in.dt_s = kDt_s;
  in.T_c_B.x() = std::nan("");
  EXPECT_THROW(alloc.allocate(in), std::invalid_argument);
  Mat3 asym = reportInertia();
  asym(0, 1) = 1e-3;
  EXPECT_THROW(Allocator(reportJets(), reportWheels(), asym, defaultParams()),
               std::invalid_argument);
  EXPECT_THROW(Allocator(reportJets(), reportWheels(), -reportInertia(), defaultParams()),
               std::invalid_argument);
  EXPECT_THROW(Allocator(JetSet{}, reportWheels(), reportInertia(), defaultParams()),
               std::invalid_argument);
}

MapParamSource allocationSource() {
  // config/allocation.yaml defaults (docs/model.md "Actuators").
  MapParamSource s;
  s.set("allocation/desaturation_tau_s", 5.0);
  s.set("allocation/wheel_probe_torque_nm", 2e-5);
  s.set("allocation/wheel_probe_period_s", 2.0);
  s.set("allocation/desaturation_done/null_floor_fraction", 0.01);
  s.set("allocation/desaturation_done/null_bleed_fraction_per_tick", 0.005);
  return s;
}

void expectConfigErrorNaming(const MapParamSource& src, const std::string& key) {
  try {
    loadAllocationParams(ParamReader(src, "allocation"));
    ADD_FAILURE() << "expected ConfigError naming " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(AllocationParams, LoaderReadsAndValidates) {
  const MapParamSource good = allocationSource();
  const AllocationParams p = loadAllocationParams(ParamReader(good, "allocation"));
  EXPECT_EQ(p.desaturation_tau_s, 5.0);
  EXPECT_EQ(p.wheel_probe_torque_Nm, 2e-5);
  EXPECT_EQ(p.wheel_probe_period_s, 2.0);
  {
    MapParamSource src = allocationSource();
    src.erase("allocation/desaturation_tau_s");
    expectConfigErrorNaming(src, "allocation/desaturation_tau_s");
  }
  const std::pair<std::string, double> bad[] = {{"allocation/desaturation_tau_s", 0.0},
                                                {"allocation/desaturation_tau_s", -5.0},
                                                {"allocation/wheel_probe_torque_nm", -1e-5},
                                                {"allocation/wheel_probe_period_s", 0.0}};
  for (const auto& [key, value] : bad) {
    MapParamSource src = allocationSource();
    src.set(key, value);
    expectConfigErrorNaming(src, key);
  }
}

TEST(AllocationParams, ConstructorRejectsInvalidParams) {
  const auto expectNaming = [](AllocationParams p, const std::string& field) {
    try {
      Allocator(reportJets(), reportWheels(), reportInertia(), p);
      ADD_FAILURE() << "expected std::invalid_argument naming " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  AllocationParams p = defaultParams();
  p.desaturation_tau_s = -1.0;
  expectNaming(p, "desaturation_tau_s");
  p.desaturation_tau_s = std::nan("");
  expectNaming(p, "desaturation_tau_s");
  p = defaultParams();
  p.wheel_probe_torque_Nm = -1e-5;
  expectNaming(p, "wheel_probe_torque_nm");
  p = defaultParams();
  p.wheel_probe_period_s = 0.0;
  expectNaming(p, "wheel_probe_period_s");
  EXPECT_NO_THROW(validate(defaultParams()));
}

// The desaturation's progress as the allocator measures it (DesaturationMonitor): done when
// no pulse would fire (momentumAtPulseQuantum over the usable jets) and the null-space
// momentum has stopped bleeding; the thresholds are config/allocation.yaml's.
TEST(DesaturationMonitor, DoneAtThePulseQuantumOnceTheNullSpaceStopsBleeding) {
  const WheelSet wheels = reportWheels();
  const JetSet jets = reportJets();
  const double dt = 0.1;
  DesaturationMonitor m(jets, wheels, defaultParams(), dt);
  // A null-space momentum n (A n = 0) of 10 % of h_max, bled by 2 % per tick (dt / tau_d).
  const Vec4 n = (Mat4::Identity() - wheels.A_rw_pinv * wheels.A_rw) * Vec4(1, 0, 0, 0);
  Vec4 h = 0.1 * wheels.max_momentum_Nms * n / n.norm();
  m.observe(h);
  for (int k = 0; k < 5; ++k) {
    h *= 0.98;
    m.observe(h);
    EXPECT_FALSE(m.removed(h)) << k;  // still bleeding
  }
  m.observe(h);  // no longer shrinking
  EXPECT_TRUE(m.removed(h));
  // A body-axis momentum of 10 pulses: not at the quantum.
  const Vec3 pulse = jets.torque_B.col(0) * dt;
  const Vec4 big = wheels.A_rw_pinv * (10.0 * pulse);
  m.observe(big);
  m.observe(big);
  EXPECT_FALSE(m.removed(big));
  EXPECT_EQ(m.removed(big), momentumAtPulseQuantum(wheels.A_rw * big, JetSelector(jets), dt));
  // The monitor drops a stuck-closed jet as the allocator does (usableJets).
  const std::array<bool, 4> closed{true, true, true, true};
  for (int j = 1; j <= 4; ++j) m.setJetStuckOff(j);
  EXPECT_EQ(m.removed(big),
            momentumAtPulseQuantum(wheels.A_rw * big, JetSelector(usableJets(jets, closed)), dt));
  EXPECT_TRUE(m.removed(big));  // no jet left: nothing more a desaturation can do
}

}  // namespace
}  // namespace adcs
