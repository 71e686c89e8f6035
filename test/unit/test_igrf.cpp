// Tests of the IGRF-14 field model (docs/model.md "Perturbation torques").
#include <erfa.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/plant/igrf.h"

#ifndef ADCS_CONFIG_DIR
#error "ADCS_CONFIG_DIR (the project's config directory) must be defined by the build"
#endif

namespace adcs {
namespace {

constexpr double kNanoTesla = 1e-9;
/// IGRF reference radius 6371.2 km (docs/model.md "Perturbation torques").
constexpr double kIgrfRadius_m = 6371.2e3;

std::string coefficientFile() { return std::string(ADCS_CONFIG_DIR) + "/data/igrf14coeffs.txt"; }

/// Every test gets the official table, parsed afresh (a few hundred microseconds).
class IgrfTest : public testing::Test {
 protected:
  const IgrfModel model_ = IgrfModel::fromFile(coefficientFile(), kIgrfRadius_m);
};

double decimalYearUtc(int year, int month, int day, int hour, int minute, double second) {
  double jd1 = 0.0;
  double jd2 = 0.0;
  EXPECT_EQ(eraDtf2d("UTC", year, month, day, hour, minute, second, &jd1, &jd2), 0);
  return decimalYearFromJd(jd1, jd2);
}

std::string writeTempFile(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream out(path);
  out << text;
  return path;
}

/// Minimal degree-1 table with two epochs (values from IGRF-14 2020.0 and 2025.0).
std::string degreeOneTable(const std::string& extra_row) {
  return "# test table\n"
         "c/s deg ord IGRF IGRF SV\n"
         "g/h n m 2020.0 2025.0 2025-30\n"
         "g 1 0 -29403.41 -29350.0 12.6\n"
         "g 1 1 -1451.37 -1410.3 10.0\n" +
         extra_row + "h 1 1 4653.35 4545.5 -21.5\n";
}

TEST_F(IgrfTest, ParsesOfficialTable) {
  // Table header: degree 1..13, epochs 1900.0 to 2025.0, SV column "2025-30".
  EXPECT_EQ(model_.maxDegree(), 13);
  EXPECT_DOUBLE_EQ(model_.firstEpoch(), 1900.0);
  EXPECT_DOUBLE_EQ(model_.validUntil(), 2030.0);
}

TEST_F(IgrfTest, CoefficientsInterpolateAndExtrapolate) {
  // Table values: g10(2020) = -29403.41, g10(2025) = -29350.0, SV(g10) = 12.6 nT/yr;
  // h11(2020) = 4653.35, h11(2025) = 4545.5, SV(h11) = -21.5 nT/yr.
  const IgrfCoefficients at_2020 = model_.coefficientsAt(2020.0, 13);
  EXPECT_NEAR(at_2020.g_T[igrfIndex(1, 0)], -29403.41 * kNanoTesla, 1e-15);
  const IgrfCoefficients mid = model_.coefficientsAt(2022.5, 13);
  EXPECT_NEAR(mid.g_T[igrfIndex(1, 0)], 0.5 * (-29403.41 - 29350.0) * kNanoTesla, 1e-15);
  EXPECT_NEAR(mid.h_T[igrfIndex(1, 1)], 0.5 * (4653.35 + 4545.5) * kNanoTesla, 1e-15);
  const IgrfCoefficients after = model_.coefficientsAt(2027.0, 13);
  EXPECT_NEAR(after.g_T[igrfIndex(1, 0)], (-29350.0 + 2.0 * 12.6) * kNanoTesla, 1e-15);
  EXPECT_NEAR(after.h_T[igrfIndex(1, 1)], (4545.5 - 2.0 * 21.5) * kNanoTesla, 1e-15);
  // Truncation: coefficients above the requested degree are zero.
  const IgrfCoefficients low = model_.coefficientsAt(2022.5, 2);
  EXPECT_EQ(low.degree, 2);
  EXPECT_NE(low.g_T[igrfIndex(2, 2)], 0.0);
  EXPECT_EQ(low.g_T[igrfIndex(3, 0)], 0.0);
}

TEST_F(IgrfTest, DecimalYearCountsDaysOfThatYear) {
  // Hand count: 2024 is a leap year (366 d); 2024-09-22 is day 266, 12:44 = 0.530556 d.
  EXPECT_NEAR(decimalYearUtc(2024, 9, 22, 12, 44, 0.0), 2024.0 + (265.0 + 764.0 / 1440.0) / 366.0,
              1e-9);
  // 2026 has 365 d; 2026-03-01 is day 60.
  EXPECT_NEAR(decimalYearUtc(2026, 3, 1, 0, 0, 0.0), 2026.0 + 59.0 / 365.0, 1e-9);
  EXPECT_NEAR(decimalYearUtc(2025, 1, 1, 0, 0, 0.0), 2025.0, 1e-9);
}

TEST_F(IgrfTest, MatchesOfficialCodeAtEpoch) {
  // Reference: official IGRF-14 code, geocentric, values given by the project (nT, N/E/D).
  const double year = decimalYearUtc(2024, 9, 22, 12, 44, 0.0);
  const IgrfCoefficients c = model_.coefficientsAt(year, 13);
  const Vec3 ned = model_.fieldNed(c, 6800e3, 12.5 * kDegToRad, -40.0 * kDegToRad);
  EXPECT_NEAR(ned.x() / kNanoTesla, 23458.4595, 0.5);
  EXPECT_NEAR(ned.y() / kNanoTesla, -6228.2707, 0.5);
  EXPECT_NEAR(ned.z() / kNanoTesla, 6606.5036, 0.5);
}

TEST_F(IgrfTest, MatchesOfficialCodeInExtrapolation) {
  // Reference: official IGRF-14 code, geocentric, values given by the project (nT, N/E/D).
  const double year = decimalYearUtc(2026, 3, 1, 0, 0, 0.0);
  const IgrfCoefficients c = model_.coefficientsAt(year, 13);
  const Vec3 ned = model_.fieldNed(c, 7100e3, -33.0 * kDegToRad, 150.0 * kDegToRad);
  EXPECT_NEAR(ned.x() / kNanoTesla, 17330.1573, 0.5);
  EXPECT_NEAR(ned.y() / kNanoTesla, 3529.0010, 0.5);
  EXPECT_NEAR(ned.z() / kNanoTesla, -35991.1465, 0.5);
}

TEST_F(IgrfTest, DegreeOneIsTiltedDipole) {
  // Closed form of the degree-1 potential V = a^3 (m . r) / r^3 with m = [g11, h11, g10]:
  // B = (a/r)^3 (3 (m . r_hat) r_hat - m), and in spherical components
  // B_r = 2 (a/r)^3 (m . r_hat), B_theta = (a/r)^3 (g10 s - (g11 c_p + h11 s_p) c),
  // B_phi = (a/r)^3 (g11 s_p - h11 c_p).
  const IgrfCoefficients c = model_.coefficientsAt(2024.5, 1);
  const double g10 = c.g_T[igrfIndex(1, 0)];
  const double g11 = c.g_T[igrfIndex(1, 1)];
  const double h11 = c.h_T[igrfIndex(1, 1)];
  const double r = 6900e3;
  const double theta = 1.1;
  const double phi = -2.3;
  const double s = std::sin(theta), co = std::cos(theta), sp = std::sin(phi), cp = std::cos(phi);
  const double f = std::pow(kIgrfRadius_m / r, 3);
  const Vec3 m_T(g11, h11, g10);
  const Vec3 r_hat(s * cp, s * sp, co);
  const Vec3 expected_E = f * (3.0 * m_T.dot(r_hat) * r_hat - m_T);
  const Vec3 b_E = model_.fieldEcef(c, r * r_hat);
  EXPECT_NEAR((b_E - expected_E).norm(), 0.0, 1e-6 * kNanoTesla);

  const Vec3 sph = model_.fieldSpherical(c, r, theta, phi);
  EXPECT_NEAR(sph.x(), 2.0 * f * m_T.dot(r_hat), 1e-6 * kNanoTesla);
  EXPECT_NEAR(sph.y(), f * (g10 * s - (g11 * cp + h11 * sp) * co), 1e-6 * kNanoTesla);
  EXPECT_NEAR(sph.z(), f * (g11 * sp - h11 * cp), 1e-6 * kNanoTesla);
}

TEST_F(IgrfTest, DipoleFallsAsInverseCube) {
  // Pure dipole: |B| scales as (a/r)^3, so doubling r divides |B| by 8 (closed form).
  const IgrfCoefficients c = model_.coefficientsAt(2024.5, 1);
  const Vec3 dir = Vec3(0.3, -0.5, 0.8).normalized();
  const double b1 = model_.fieldEcef(c, 7000e3 * dir).norm();
  const double b2 = model_.fieldEcef(c, 14000e3 * dir).norm();
  EXPECT_NEAR(b1 / b2, 8.0, 1e-12);
}

TEST_F(IgrfTest, EcefEqualsNedRotatedByHand) {
  // NED basis at geocentric latitude lat, longitude lon, written out by hand:
  // n = [-sin(lat) cos(lon), -sin(lat) sin(lon), cos(lat)], e = [-sin(lon), cos(lon), 0],
  // d = -[cos(lat) cos(lon), cos(lat) sin(lon), sin(lat)].
  const IgrfCoefficients c = model_.coefficientsAt(2024.7, 13);
  const double lat = -0.7;
  const double lon = 2.2;
  const double r = 6950e3;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  const Vec3 n(-sl * co, -sl * so, cl);
  const Vec3 e(-so, co, 0.0);
  const Vec3 d(-cl * co, -cl * so, -sl);
  const Vec3 ned = model_.fieldNed(c, r, lat, lon);
  const Vec3 expected_E = ned.x() * n + ned.y() * e + ned.z() * d;
  const Vec3 b_E = model_.fieldEcef(c, -r * d);
  EXPECT_NEAR((b_E - expected_E).norm(), 0.0, 1e-6 * kNanoTesla);
  // Spherical components relate to NED as N = -B_theta, E = B_phi, D = -B_r.
  const Vec3 sph = model_.fieldSpherical(c, r, 0.5 * kPi - lat, lon);
  EXPECT_NEAR(ned.x(), -sph.y(), 1e-6 * kNanoTesla);
  EXPECT_NEAR(ned.y(), sph.z(), 1e-6 * kNanoTesla);
  EXPECT_NEAR(ned.z(), -sph.x(), 1e-6 * kNanoTesla);
}

TEST_F(IgrfTest, PolesAreFiniteAndContinuous) {
  // On the axis the field must be finite and equal the limit from nearby points, approached
  // from several longitudes. The field gradient is below ~0.03 nT/m here (|B| ~ 5e4 nT,
  // degree <= 13, r = 7000 km), so 7 mm (eps 1e-9, regular branch) or 7 um (eps 1e-12,
  // pole branch) off the axis the field differs by < 1e-3 nT.
  const IgrfCoefficients c = model_.coefficientsAt(2024.7, 13);
  const double r = 7000e3;
  for (double z_sign : {1.0, -1.0}) {
    const Vec3 on_axis = model_.fieldEcef(c, Vec3(0.0, 0.0, z_sign * r));
    ASSERT_TRUE(on_axis.allFinite());
    for (double eps : {1e-9, 1e-12}) {
      for (double phi : {0.0, 1.0, 2.5, -2.0}) {
        const Vec3 near(r * eps * std::cos(phi), r * eps * std::sin(phi),
                        z_sign * r * std::sqrt(1.0 - eps * eps));
        EXPECT_NEAR((model_.fieldEcef(c, near) - on_axis).norm(), 0.0, 1e-3 * kNanoTesla);
      }
    }
    const Vec3 sph = model_.fieldSpherical(c, r, z_sign > 0.0 ? 0.0 : kPi, 0.4);
    EXPECT_TRUE(sph.allFinite());
  }
}

TEST_F(IgrfTest, ContinuousAcrossLastEpoch) {
  // At exactly 2025.0 interpolation (2020-2025) and SV extrapolation both give the 2025
  // table values; a millisecond-scale step either side must not jump (|dB/dt| ~ 100 nT/yr).
  const Vec3 r_E(4000e3, -3000e3, 4500e3);
  const double dt = 1e-6;
  const Vec3 before = model_.fieldEcef(model_.coefficientsAt(2025.0 - dt, 13), r_E);
  const Vec3 at = model_.fieldEcef(model_.coefficientsAt(2025.0, 13), r_E);
  const Vec3 after = model_.fieldEcef(model_.coefficientsAt(2025.0 + dt, 13), r_E);
  EXPECT_NEAR((before - at).norm(), 0.0, 1e-3 * kNanoTesla);
  EXPECT_NEAR((after - at).norm(), 0.0, 1e-3 * kNanoTesla);
  // 2025.0 table value of g10 (igrf14coeffs.txt).
  EXPECT_NEAR(model_.coefficientsAt(2025.0, 13).g_T[igrfIndex(1, 0)], -29350.0 * kNanoTesla, 1e-15);
}

TEST_F(IgrfTest, RejectsBadDegreeAndYear) {
  EXPECT_THROW(model_.coefficientsAt(2024.5, 0), std::invalid_argument);
  EXPECT_THROW(model_.coefficientsAt(2024.5, 14), std::invalid_argument);
  EXPECT_NO_THROW(model_.coefficientsAt(1900.0, 13));
  EXPECT_NO_THROW(model_.coefficientsAt(2030.0, 13));
  try {
    model_.coefficientsAt(1899.5, 13);
    FAIL() << "year 1899.5 accepted";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("1899.5"), std::string::npos) << e.what();
  }
  try {
    model_.coefficientsAt(2030.25, 13);
    FAIL() << "year 2030.25 accepted";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("2030.25"), std::string::npos) << e.what();
  }
  EXPECT_THROW(model_.coefficientsAt(std::nan(""), 13), std::out_of_range);
  EXPECT_THROW(IgrfModel::fromFile(coefficientFile(), 0.0), std::invalid_argument);
}

TEST_F(IgrfTest, UnreadableFileNamesTheFile) {
  const std::string path = testing::TempDir() + "no_such_igrf_table.txt";
  try {
    IgrfModel::fromFile(path, kIgrfRadius_m);
    FAIL() << "missing file accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(IgrfTest, MalformedLineNamesFileAndLine) {
  // The good table parses; the same table with a bad number on line 6 must not.
  const std::string good = writeTempFile("igrf_good.txt", degreeOneTable(""));
  EXPECT_EQ(IgrfModel::fromFile(good, kIgrfRadius_m).maxDegree(), 1);
  const std::string bad = writeTempFile("igrf_bad.txt", degreeOneTable("g 1 x 1.0 2.0 3.0\n"));
  try {
    IgrfModel::fromFile(bad, kIgrfRadius_m);
    FAIL() << "malformed line accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad), std::string::npos) << what;
    EXPECT_NE(what.find("line 6"), std::string::npos) << what;
  }
  const std::string short_row =
      writeTempFile("igrf_short.txt", degreeOneTable("g 2 0 -2499.78 -2556.2\n"));
  EXPECT_THROW(IgrfModel::fromFile(short_row, kIgrfRadius_m), ConfigError);
  const std::string missing = writeTempFile(
      "igrf_missing.txt", "g/h n m 2020.0 2025.0 2025-30\ng 1 0 -29403.41 -29350.0 12.6\n");
  EXPECT_THROW(IgrfModel::fromFile(missing, kIgrfRadius_m), ConfigError);
}

}  // namespace
}  // namespace adcs
