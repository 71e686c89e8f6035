// Time, frames, orbit and Sun: against the report, docs/model.md, closed forms and
// independent published formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/frames.h"
#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/common/sun.h"

using namespace adcs;

namespace {

OrbitParams defaultOrbit() {
  const MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  return loadOrbitParams(ParamReader(cfg, "orbit"));
}

void expectRightHandedRotation(const Mat3& A) {
  EXPECT_LT((A * A.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(A.determinant(), 1.0, 1e-12);
  // Rows are the frame's axes: x cross y must be z.
  EXPECT_LT((A.row(0).cross(A.row(1)) - A.row(2)).norm(), 1e-12);
}

}  // namespace

TEST(Time, EpochIsTheReportsInstantAndRosTimeBase) {
  // docs/model.md: t0 = 2024-09-22T12:44:00Z, ROS time = 1727009040 + t (UNIX time of t0,
  // computed independently: 19988 days since 1970-01-01 = 1726963200 s, plus 12:44).
  const UtcJd t0 = parseIso8601("2024-09-22T12:44:00");
  EXPECT_DOUBLE_EQ(unixSeconds(t0), 1727009040.0);
  EXPECT_DOUBLE_EQ(19988.0 * 86400.0 + 12 * 3600 + 44 * 60, 1727009040.0);
  EXPECT_EQ(formatIso8601(addSeconds(t0, 90.5)), "2024-09-22T12:45:30.500Z");
  EXPECT_NEAR(unixSeconds(addSeconds(t0, 1000.0)) - unixSeconds(t0), 1000.0, 1e-5);
  EXPECT_THROW(parseIso8601("2024-13-22T12:44:00"), std::invalid_argument);
  EXPECT_THROW(parseIso8601("yesterday"), std::invalid_argument);
  EXPECT_THROW(parseIso8601("2024-09-22T12:44:00+02"), std::invalid_argument);
}

TEST(Time, GmstAgreesWithMeeusFormula) {
  // Meeus, Astronomical Algorithms, eq. 12.4 (IAU 1982 GMST), independent of ERFA:
  // theta = 280.46061837 + 360.98564736629 d + 0.000387933 T^2 - T^3/38710000 [deg],
  // d = JD - 2451545.0, T = d / 36525. GMST06 and GMST82 differ by well under 1e-6 rad now.
  for (const char* when : {"2024-09-22T12:44:00", "2026-03-01T00:00:00", "2000-01-01T12:00:00"}) {
    const UtcJd t = parseIso8601(when);
    const double d = (t.jd1 - 2451545.0) + t.jd2;
    const double T = d / 36525.0;
    double deg = 280.46061837 + 360.98564736629 * d + 0.000387933 * T * T - T * T * T / 38710000.0;
    deg = std::fmod(deg, 360.0);
    if (deg < 0) deg += 360.0;
    EXPECT_NEAR(gmstRad(t), deg * kDegToRad, 2e-6) << when;
  }
  // The mission clock's fast GMST equals the full one.
  const MissionClock clock = MissionClock::fromIso8601("2024-09-22T12:44:00");
  EXPECT_NEAR(clock.gmstRad(5677.0), gmstRad(clock.utc(5677.0)), 1e-9);
}

TEST(Frames, ElementaryRotationsFollowDecisions) {
  // docs/model.md: R1(a) = [[1,0,0],[0,c,s],[0,-s,c]] (the report's sign typo fixed).
  const double a = 0.3;
  Mat3 r1;
  r1 << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
  EXPECT_LT((R1(a) - r1).norm(), 1e-15);
  // Frame rotations: R3(a) maps components of a vector into a frame rotated by +a about z.
  EXPECT_LT((R3(kPi / 2) * Vec3::UnitX() - Vec3(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((R2(kPi / 2) * Vec3::UnitX() - Vec3(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((skew(Vec3(1, 2, 3)) * Vec3(-2, 0.5, 4) - Vec3(1, 2, 3).cross(Vec3(-2, 0.5, 4))).norm(),
            1e-15);
}

TEST(Frames, DcmHelpers) {
  const Mat3 A = (R1(0.2) * R2(-0.7) * R3(1.1));
  Mat3 noisy = A;
  noisy(0, 1) += 1e-4;
  noisy(2, 2) -= 2e-4;
  EXPECT_TRUE(isRotation(orthonormalize(noisy), 1e-12));
  EXPECT_LT((orthonormalize(noisy) - A).norm(), 5e-4);
  EXPECT_NEAR(rotationAngle(R3(0.25)), 0.25, 1e-15);
  EXPECT_NEAR(rotationAngle(R1(1e-9)), 1e-9, 1e-20);  // small angles keep their precision
  EXPECT_NEAR(errorAngle(R2(0.4) * A, A), 0.4, 1e-12);
  // Constant rate about z for t: A(t) = R3(w t) A(0) (closed form).
  EXPECT_LT((propagateDcm(A, Vec3(0, 0, 0.1), 2.0) - R3(0.2) * A).norm(), 1e-14);
  // Quaternion edge: orientation of B in N has rotation matrix A_BN^T; round trip.
  const Eigen::Quaterniond q = orientationQuaternion(A);
  EXPECT_LT((q.toRotationMatrix() - A.transpose()).norm(), 1e-14);
  EXPECT_LT((dcmFromOrientation(q) - A).norm(), 1e-14);
}

TEST(Orbit, ReportValues) {
  // docs/model.md: a = 6878.137 km, e = 0.0145388, period 5676.98 s (report 5677.061 s with
  // rounded constants, 0.002 % apart).
  const KeplerOrbit orbit(defaultOrbit());
  EXPECT_NEAR(orbit.semiMajorAxis_m(), 6878137.0, 1e-6);
  EXPECT_NEAR(orbit.eccentricity(), 0.0145388, 1e-7);
  EXPECT_NEAR(orbit.period_s(), 5676.98, 0.01);
  EXPECT_NEAR(orbit.period_s(), 5677.061, 5677.061 * 2.5e-5);
  const OrbitState s0 = orbit.at(0.0);
  // theta(t0) = 0: at pericenter, on +X (RAAN = argp = 0), r = a (1 - e).
  EXPECT_NEAR(s0.radius_m, 6378137.0 + 400e3, 1e-6);
  EXPECT_NEAR(s0.r_N.normalized().x(), 1.0, 1e-15);
  EXPECT_NEAR(s0.true_anomaly_rad, 0.0, 1e-15);
  // Inclination: the orbit normal makes 6 deg with ECI z.
  EXPECT_NEAR(std::acos(s0.r_N.cross(s0.v_N).normalized().z()), 6.0 * kDegToRad, 1e-12);
}

TEST(Orbit, KeplerAgreesWithIntegratedTrueAnomalyRate) {
  // docs/model.md eq. (1) fixed: theta_dot = n (1 + e cos theta)^2 / (1 - e^2)^(3/2); RK4 of it
  // must agree with Kepler's equation to 1e-9 rad over one orbit.
  const KeplerOrbit orbit(defaultOrbit());
  const double n = orbit.meanMotion_rad_s(), e = orbit.eccentricity();
  auto rate = [&](double th) {
    return n * std::pow(1 + e * std::cos(th), 2) / std::pow(1 - e * e, 1.5);
  };
  double th = 0.0;
  const double dt = 1.0;
  const long steps = static_cast<long>(orbit.period_s() / dt);
  double max_err = 0.0;
  for (long k = 1; k <= steps; ++k) {
    const double k1 = rate(th), k2 = rate(th + 0.5 * dt * k1), k3 = rate(th + 0.5 * dt * k2),
                 k4 = rate(th + dt * k3);
    th += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double kep = orbit.at(k * dt).true_anomaly_rad;
    max_err = std::max(max_err, std::abs(std::remainder(th - kep, kTwoPi)));
  }
  EXPECT_LT(max_err, 1e-9);
}

TEST(Orbit, ConservesEnergyAndAngularMomentumAndFindsPericenters) {
  const KeplerOrbit orbit(defaultOrbit());
  const double mu = orbit.mu_m3_s2();
  const OrbitState s0 = orbit.at(0.0);
  const double E0 = 0.5 * s0.v_N.squaredNorm() - mu / s0.radius_m;
  const Vec3 h0 = s0.r_N.cross(s0.v_N);
  EXPECT_NEAR(E0, -mu / (2 * orbit.semiMajorAxis_m()), 1e-9 * std::abs(E0));  // vis-viva
  for (double t = 0; t < 3 * orbit.period_s(); t += 123.4) {
    const OrbitState s = orbit.at(t);
    EXPECT_NEAR(0.5 * s.v_N.squaredNorm() - mu / s.radius_m, E0, 1e-9 * std::abs(E0));
    EXPECT_LT((s.r_N.cross(s.v_N) - h0).norm(), 1e-9 * h0.norm());
    EXPECT_NEAR(s.true_anomaly_rate_rad_s, h0.norm() / (s.radius_m * s.radius_m), 1e-15);
  }
  EXPECT_NEAR(orbit.pericenterTime_s(1), orbit.period_s(), 1e-6);
  EXPECT_TRUE(orbit.pericenterBetween(orbit.period_s() - 0.05, orbit.period_s() + 0.05));
  EXPECT_FALSE(orbit.pericenterBetween(100.0, 200.0));
  EXPECT_FALSE(orbit.pericenterBetween(0.0, 0.1));  // t0 itself is not "crossed" after it
}

TEST(Frames, LvlhAndSunFramesAreRightHandedAndLvlhRateIsThetaDot) {
  const KeplerOrbit orbit(defaultOrbit());
  const MissionClock clock = MissionClock::fromIso8601("2024-09-22T12:44:00");
  SunParams sp;
  sp.earth_radius_m = 6378137.0;
  sp.ephemeris_knot_s = 60.0;
  SunModel sun(sp, clock);
  for (double t = 0; t < 90 * 86400.0; t += 86400.0 * 3.7 + 1234.5) {
    const OrbitState s = orbit.at(t);
    const Mat3 L = A_LN(s.r_N, s.v_N);
    expectRightHandedRotation(L);
    EXPECT_LT((L * s.r_N.normalized() - Vec3::UnitZ()).norm(), 1e-12);  // z radial out
    EXPECT_GT((L * s.v_N).x(), 0.0);                                    // x along track
    const Mat3 S = A_SN(sun.position_N(t).normalized(), L.row(1).transpose());
    expectRightHandedRotation(S);
    EXPECT_LT((S * sun.position_N(t).normalized() - Vec3::UnitZ()).norm(), 1e-12);
    EXPECT_NEAR(S.row(0).dot(L.row(1)), 0.0, 1e-12);  // x normal to the orbit normal
    // LVLH rate: dA/dt = -[w x] A, by central differences, equals [0, theta_dot, 0].
    const double h = 0.01;
    const Mat3 Ld = (A_LN(orbit.at(t + h).r_N, orbit.at(t + h).v_N) -
                     A_LN(orbit.at(t - h).r_N, orbit.at(t - h).v_N)) /
                    (2 * h);
    const Mat3 W = -Ld * L.transpose();
    const Vec3 w(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((w - omega_LN_L(s.r_N, s.v_N)).norm(), 1e-9);
    EXPECT_NEAR(omega_LN_L(s.r_N, s.v_N).y(), s.true_anomaly_rate_rad_s, 1e-15);
  }
}

TEST(Sun, EphemerisAtTheEquinox) {
  // At the 2024 September equinox (2024-09-22T12:44Z) the Sun is at RA 180 deg, Dec 0 of
  // date (docs/model.md); Earth-Sun distance 1.0035 AU that day (Astronomical Almanac 2024:
  // 1.00346). Tolerances: nutation (< 17") and aberration (20") are not modelled.
  SunParams sp;
  sp.earth_radius_m = 6378137.0;
  sp.ephemeris_knot_s = 60.0;
  const SunModel sun(sp, MissionClock::fromIso8601("2024-09-22T12:44:00"));
  const Vec3 r = sun.ephemerisPosition_N(0.0);
  const double ra = std::atan2(r.y(), r.x()) * kRadToDeg;
  const double dec = std::asin(r.z() / r.norm()) * kRadToDeg;
  EXPECT_NEAR(std::abs(ra), 180.0, 0.02);
  EXPECT_NEAR(dec, 0.0, 0.01);
  EXPECT_NEAR(r.norm() / kAstronomicalUnit_m, 1.00346, 3e-4);
}

TEST(Sun, InterpolatedEphemerisMatchesErfa) {
  SunParams sp;
  sp.earth_radius_m = 6378137.0;
  sp.ephemeris_knot_s = 60.0;
  SunModel sun(sp, MissionClock::fromIso8601("2024-09-22T12:44:00"));
  for (double t = 0.0; t < 20000.0; t += 37.3) {
    const Vec3 a = sun.position_N(t), b = sun.ephemerisPosition_N(t);
    EXPECT_LT(a.normalized().cross(b.normalized()).norm(), 1e-9);
    EXPECT_NEAR(a.norm(), b.norm(), 10.0);
  }
}

namespace {

SunModel reportSun(EclipseModelKind eclipse = EclipseModelKind::kCylindrical) {
  SunParams sp;
  sp.model = SunModelKind::kReport;
  sp.year_length_s = 365.2563194 * 86400.0;
  sp.earth_radius_m = 6378137.0;
  sp.eclipse = eclipse;
  sp.sun_radius_m = 695700e3;
  return SunModel(sp, MissionClock::fromIso8601("2024-09-22T12:44:00"));
}

// Times (s) at which the lit fraction switches during the first orbit, for positions r(t).
template <typename Position>
std::vector<double> shadowSwitches(SunModel& sun, double period, Position r_at) {
  std::vector<double> out;
  double prev = sun.litFraction(r_at(0.0), sun.position_N(0.0));
  for (double t = 0.5; t < period; t += 0.5) {
    const double lit = sun.litFraction(r_at(t), sun.position_N(t));
    if (lit != prev) out.push_back(t);
    prev = lit;
  }
  return out;
}

}  // namespace

TEST(Sun, ReportModelEclipseTableAndWhereTheReportsNumbersComeFrom) {
  // sun_model: report, lambda0 = 0: the Sun on +X, the orbit's node line. The cylindrical
  // shadow boundary is where r(theta) sin(theta) = R; Kepler's equation turns that into a
  // time (closed form below, independent of the propagator). The report's table, sunlit
  // 0-1736 s and 3944-5677 s, is 18 s off these on each side: it was computed with the slip
  // of its eq. (1) (sqrt(mu/r^3) for n), which docs/model.md fixes. Integrating that slipped
  // equation here reproduces the report's 1736 s and 3944 s within 5 s, which shows the gap
  // is the slip and not the shadow or Sun model.
  const KeplerOrbit orbit(defaultOrbit());
  const double e = orbit.eccentricity(), a = orbit.semiMajorAxis_m(), R = 6378137.0;
  const double p = a * (1 - e * e), n = orbit.meanMotion_rad_s();
  auto boundary = [&](double lo, double hi) {  // bisection on p sin(th) / (1 + e cos th) = R
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      const double f = p * std::sin(mid) / (1 + e * std::cos(mid)) - R;
      ((f > 0) == (p * std::sin(lo) / (1 + e * std::cos(lo)) - R > 0) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  auto timeOf = [&](double th) {
    double E = 2 * std::atan(std::sqrt((1 - e) / (1 + e)) * std::tan(th / 2));
    if (E < 0) E += kTwoPi;
    return (E - e * std::sin(E)) / n;
  };
  const double t_in = timeOf(boundary(kPi / 2, kPi));
  const double t_out = timeOf(kTwoPi - boundary(kPi / 2, kPi));
  SunModel sun = reportSun();
  const auto kepler =
      shadowSwitches(sun, orbit.period_s(), [&](double t) { return orbit.at(t).r_N; });
  ASSERT_EQ(kepler.size(), 2u);
  EXPECT_NEAR(kepler[0], t_in, 1.0);
  EXPECT_NEAR(kepler[1], t_out, 1.0);
  EXPECT_NEAR(kepler[0], 1754.0, 1.0);
  EXPECT_NEAR(kepler[1], 3924.5, 1.0);

  // The report's eq. (1) as printed, RK4 at 0.5 s; position from theta in the perifocal frame.
  const double mu = orbit.mu_m3_s2();
  auto slipped = [&](double th) {
    const double r = p / (1 + e * std::cos(th));
    return std::pow(1 + e * std::cos(th), 2) / std::pow(1 - e * e, 1.5) *
           std::sqrt(mu / (r * r * r));
  };
  std::vector<double> theta_of_step{0.0};
  for (int k = 0; k < 2 * 5700; ++k) {
    const double th = theta_of_step.back(), h = 0.5;
    const double k1 = slipped(th), k2 = slipped(th + h / 2 * k1), k3 = slipped(th + h / 2 * k2),
                 k4 = slipped(th + h * k3);
    theta_of_step.push_back(th + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  }
  const auto report = shadowSwitches(sun, orbit.period_s(), [&](double t) {
    const double th = theta_of_step[static_cast<std::size_t>(std::lround(t / 0.5))];
    const double r = p / (1 + e * std::cos(th));
    return Vec3(orbit.A_PN().transpose() * Vec3(r * std::cos(th), r * std::sin(th), 0));
  });
  ASSERT_EQ(report.size(), 2u);
  EXPECT_NEAR(report[0], 1736.0, 5.0);
  EXPECT_NEAR(report[1], 3944.0, 5.0);
}

TEST(Sun, ConicalShadowHasPenumbra) {
  // Closed-form disc overlap (Montenbruck & Gill 3.4): no overlap -> 1, total -> 0,
  // half of the disc centre-on-limb for equal tiny discs -> 0.5.
  EXPECT_DOUBLE_EQ(discVisibleFraction(0.01, 0.02, 0.05), 1.0);
  EXPECT_DOUBLE_EQ(discVisibleFraction(0.01, 0.5, 0.1), 0.0);
  EXPECT_NEAR(discVisibleFraction(0.01, 0.01, 0.0 + 1e-15), 0.0, 1e-9);
  EXPECT_NEAR(discVisibleFraction(1e-3, 1.0, 1.0), 0.5, 1e-3);  // straight limb through the centre
  EXPECT_NEAR(discVisibleFraction(0.02, 0.01, 0.0), 1.0 - 0.25, 1e-12);  // annular
  // Along the orbit: the conical model goes 1 -> (0,1) -> 0 around the cylindrical boundary,
  // monotonically, over a penumbra of some seconds.
  const KeplerOrbit orbit(defaultOrbit());
  SunModel sun = reportSun(EclipseModelKind::kConical);
  double prev = 1.0;
  double first_partial = -1, first_dark = -1;
  for (double t = 1600; t < 1900; t += 0.1) {
    const double f = sun.litFraction(orbit.at(t).r_N, sun.position_N(t));
    EXPECT_LE(f, prev + 1e-12);
    if (f < 1.0 && first_partial < 0) first_partial = t;
    if (f == 0.0 && first_dark < 0) first_dark = t;
    prev = f;
  }
  ASSERT_GT(first_partial, 0);
  ASSERT_GT(first_dark, first_partial);
  EXPECT_GT(first_dark - first_partial, 3.0);  // penumbra lasts seconds in LEO
  EXPECT_LT(first_dark - first_partial, 30.0);
  EXPECT_NEAR(0.5 * (first_partial + first_dark), 1754.0, 5.0);  // the cylinder's boundary
}
