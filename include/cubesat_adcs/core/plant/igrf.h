// International Geomagnetic Reference Field (IGRF-14) main-field model: Schmidt
// semi-normalised spherical harmonics read from the official coefficient table
// (config/data/igrf14coeffs.txt), interpolated in time between the 5-year epochs and
// extrapolated with the secular variation after the last one (docs/model.md "Perturbation
// torques").
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Largest spherical-harmonic degree the coefficient storage holds (IGRF stops at 13).
constexpr int kIgrfMaxDegree = 13;
/// Number of (n, m) slots for 0 <= m <= n <= kIgrfMaxDegree (slot of n = 0 unused).
constexpr int kIgrfCoefficientCount = (kIgrfMaxDegree + 1) * (kIgrfMaxDegree + 2) / 2;

/// Slot of the Gauss coefficient of degree n and order m in IgrfCoefficients::g_T / h_T.
constexpr int igrfIndex(int n, int m) { return n * (n + 1) / 2 + m; }

/// Gauss coefficients of the field at one instant, truncated at `degree`.
struct IgrfCoefficients {
  int degree = 0;             ///< highest degree used by the field evaluation (1..13)
  double decimal_year = 0.0;  ///< instant the coefficients were evaluated for [yr]
  std::array<double, kIgrfCoefficientCount> g_T{};  ///< g_n^m at igrfIndex(n, m) [T]
  std::array<double, kIgrfCoefficientCount> h_T{};  ///< h_n^m at igrfIndex(n, m) [T] (0 for m=0)
};

/// IGRF coefficient table plus the field synthesis. Field evaluation allocates nothing.
class IgrfModel {
 public:
  /// Parse an IGRF coefficient table; throws ConfigError naming the file (and the line number
  /// for a malformed line), std::invalid_argument when reference_radius_m is not positive.
  static IgrfModel fromFile(const std::string& path, double reference_radius_m);

  /// Highest degree present in the table.
  int maxDegree() const { return max_degree_; }
  /// Reference radius a of the expansion [m].
  double referenceRadius_m() const { return reference_radius_m_; }
  /// First epoch and end of validity (last epoch plus the secular-variation span) [yr].
  double firstEpoch() const { return epochs_.front(); }
  double validUntil() const { return valid_until_; }

  /// Coefficients at a decimal year, truncated at `degree`. Throws std::out_of_range naming
  /// the year outside [firstEpoch, validUntil], std::invalid_argument for degree outside
  /// [1, maxDegree].
  IgrfCoefficients coefficientsAt(double decimal_year, int degree) const;

  /// Geocentric spherical components [B_r, B_theta, B_phi] [T] at radius r [m], colatitude
  /// and east longitude [rad]. B_theta points south, B_phi east. Finite at the poles.
  Vec3 fieldSpherical(const IgrfCoefficients& c, double r_m, double colat_rad,
                      double lon_rad) const;
  /// Local geocentric North/East/Down components [T]: N = -B_theta, E = B_phi, D = -B_r.
  Vec3 fieldNed(const IgrfCoefficients& c, double r_m, double geocentric_lat_rad,
                double lon_rad) const;
  /// Field in ECEF Cartesian components [T] at the ECEF position r_E_m [m].
  Vec3 fieldEcef(const IgrfCoefficients& c, const Vec3& r_E_m) const;

 private:
  IgrfModel() = default;
  /// Spherical components from the point's radius and the cos/sin of colatitude, longitude.
  Vec3 synthesize(const IgrfCoefficients& c, double r_m, double cos_theta, double sin_theta,
                  double cos_phi, double sin_phi) const;
  void initRecursionConstants();

  double reference_radius_m_ = 0.0;
  int max_degree_ = 0;
  std::vector<double> epochs_;  ///< model epochs [yr], strictly increasing
  double valid_until_ = 0.0;    ///< end of the secular-variation extrapolation [yr]
  std::vector<std::array<double, kIgrfCoefficientCount>> g_T_;  ///< per epoch [T]
  std::vector<std::array<double, kIgrfCoefficientCount>> h_T_;  ///< per epoch [T]
  std::array<double, kIgrfCoefficientCount> g_sv_T_yr_{};       ///< secular variation [T/yr]
  std::array<double, kIgrfCoefficientCount> h_sv_T_yr_{};       ///< secular variation [T/yr]
  /// Three-term recursion in n of the Schmidt functions: P_n^m = a c P_{n-1}^m - b P_{n-2}^m.
  std::array<double, kIgrfCoefficientCount> rec_a_{};
  std::array<double, kIgrfCoefficientCount> rec_b_{};
  /// Sectoral recursion P_n^n = k_n sin(theta) P_{n-1}^{n-1}.
  std::array<double, kIgrfMaxDegree + 1> sectoral_k_{};
};

/// Decimal year of a UTC instant given as a two-part Julian date (ERFA convention), as the
/// IGRF programs count it: year + (day_of_year - 1 + fraction_of_day) / days_in_that_year.
/// Throws std::out_of_range when ERFA cannot turn the date into a calendar date.
double decimalYearFromJd(double jd1, double jd2);

}  // namespace adcs
