// DesaturationLog on synthetic ticks, against numbers worked out by hand: a constant torque
// integrates to torque x time, rotated into ECI by the attitude; a window's propellant is the
// difference of the cumulative propellant at its ends.
#include <gtest/gtest.h>

#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/mission/desaturation_log.h"

namespace adcs {
namespace {

TickRecord tick(double t_s, Mode mode, double propellant_kg) {
  TickRecord r;
  r.t_s = t_s;
  r.command.mode = mode;
  r.truth.propellant_used_kg = propellant_kg;
  r.truth.h_rw_Nms = Vec4(1e-4, 0.0, 0.0, 0.0);
  r.disturbances.gg_B = Vec3(2e-7, 0.0, 0.0);
  r.disturbances.srp_B = Vec3(0.0, 0.0, 1e-7);
  return r;
}

TEST(DesaturationLog, OneWindowAndTheImpulseBeforeIt) {
  Mat34 A_rw = Mat34::Zero();
  A_rw(1, 0) = 1.0;  // wheel 1 spins about body y
  DesaturationLog log(A_rw, 0.1);
  const Mat3 A_BN = R3(kPi / 2.0);  // a rotation about z: body z = ECI z
  for (int k = 0; k < 100; ++k) {   // 10 s of Sun pointing
    TickRecord r = tick(0.1 * k, Mode::SUN_POINTING, 1e-3);
    r.truth.A_BN = A_BN;
    log.add(r);
  }
  for (int k = 100; k < 120; ++k)
    log.add(tick(0.1 * k, Mode::DESATURATION, 1e-3 + 1e-7 * (k - 100)));
  TickRecord after = tick(12.0, Mode::EARTH_POINTING, 1e-3 + 2.5e-6);
  after.truth.h_rw_Nms = Vec4(2e-5, 0.0, 0.0, 0.0);
  log.add(after);
  ASSERT_EQ(log.windows().size(), 1u);
  const DesaturationWindow& w = log.windows()[0];
  EXPECT_DOUBLE_EQ(w.t_start_s, 10.0);
  EXPECT_DOUBLE_EQ(w.t_end_s, 12.0);
  EXPECT_DOUBLE_EQ(w.interval_s, 10.0);
  EXPECT_EQ(w.h_start_B, Vec3(0.0, 1e-4, 0.0));  // A_rw h: wheel 1 about body y
  EXPECT_EQ(w.h_end_B, Vec3(0.0, 2e-5, 0.0));
  EXPECT_NEAR(w.propellant_g, 2.5e-3, 1e-12);  // 2.5e-6 kg from its first tick to the next
  EXPECT_EQ(w.next_mode, "EARTH_POINTING");
  // 100 ticks of 0.1 s of 2e-7 N m about body x: A_NB (2e-7, 0, 0) x 10 s, A_NB = A_BN^T.
  const Vec3 gg_N = A_BN.transpose() * Vec3(2e-7, 0.0, 0.0) * 10.0;
  EXPECT_LT((w.impulse_gg_N - gg_N).norm(), 1e-18);
  EXPECT_NEAR(w.impulse_gg_N.norm(), 2e-6, 1e-18);
  EXPECT_NEAR(w.impulse_srp_N.z(), 1e-6, 1e-18);  // body z = ECI z
  EXPECT_EQ(w.impulse_ad_N, Vec3::Zero());
  // The row carries the norms.
  EXPECT_NE(DesaturationLog::csvRow(w).find("EARTH_POINTING"), std::string::npos);
}

}  // namespace
}  // namespace adcs
