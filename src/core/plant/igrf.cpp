#include "cubesat_adcs/core/plant/igrf.h"

#include <erfa.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cubesat_adcs/core/common/param_source.h"

namespace adcs {

namespace {

/// The table is in nT and nT/yr; the model works in T and T/yr.
constexpr double kNanoTeslaToTesla = 1e-9;

/// Below this |sin(colatitude)| the point is treated as a pole, where P_n^m / sin(theta)
/// is replaced by its limit dP_n^m/dtheta / cos(theta) (relative error ~ sin^2 = 1e-20).
constexpr double kPoleSinThreshold = 1e-10;

std::vector<std::string> splitWhitespace(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> tokens;
  std::string token;
  while (is >> token) tokens.push_back(token);
  return tokens;
}

bool parseDouble(const std::string& token, double* value) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool parseInt(const std::string& token, int* value) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(token.c_str(), &end, 10);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE ||
      v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    return false;
  }
  *value = static_cast<int>(v);
  return true;
}

/// Parser state for one coefficient file; every error names the file (and the line).
class TableParser {
 public:
  explicit TableParser(const std::string& path) : path_(path) {}

  [[noreturn]] void failLine(int line_no, const std::string& what) const {
    throw ConfigError("IGRF coefficient file '" + path_ + "' line " + std::to_string(line_no) +
                      ": " + what);
  }
  [[noreturn]] void failFile(const std::string& what) const {
    throw ConfigError("IGRF coefficient file '" + path_ + "': " + what);
  }

  /// "g/h n m 1900.0 ... 2025.0 2025-30": the epochs, then the secular-variation span.
  void parseEpochHeader(const std::vector<std::string>& tokens, int line_no) {
    if (!epochs_.empty()) failLine(line_no, "second 'g/h n m' epoch header");
    if (tokens.size() < 5) failLine(line_no, "epoch header needs at least one epoch and SV");
    for (size_t i = 3; i + 1 < tokens.size(); ++i) {
      double epoch = 0.0;
      if (!parseDouble(tokens[i], &epoch)) failLine(line_no, "bad epoch '" + tokens[i] + "'");
      if (!epochs_.empty() && !(epoch > epochs_.back())) {
        failLine(line_no, "epochs must be strictly increasing at '" + tokens[i] + "'");
      }
      epochs_.push_back(epoch);
    }
    const std::string& sv_label = tokens.back();
    const size_t dash = sv_label.find('-');
    int sv_start = 0;
    int sv_end = 0;
    if (dash == std::string::npos || !parseInt(sv_label.substr(0, dash), &sv_start) ||
        !parseInt(sv_label.substr(dash + 1), &sv_end)) {
      failLine(line_no,
               "secular-variation column label '" + sv_label + "' is not of the form YYYY-YY");
    }
    if (sv_start != epochs_.back()) {
      failLine(line_no,
               "secular-variation span '" + sv_label + "' does not start at the last epoch");
    }
    // A two-digit end year ("2025-30") counts within the century of the start year.
    if (sv_end < 100) {
      sv_end += sv_start - sv_start % 100;
      if (sv_end <= sv_start) sv_end += 100;
    }
    if (sv_end <= sv_start) failLine(line_no, "secular-variation span '" + sv_label + "' is empty");
    valid_until_ = sv_end;
  }

  /// "g|h n m v_epoch1 ... v_epochK SV".
  void parseRow(const std::vector<std::string>& tokens, int line_no) {
    if (epochs_.empty()) failLine(line_no, "coefficient row before the 'g/h n m' epoch header");
    const bool is_g = tokens[0] == "g";
    int n = 0;
    int m = 0;
    if (tokens.size() < 3 || !parseInt(tokens[1], &n) || !parseInt(tokens[2], &m)) {
      failLine(line_no, "degree and order must be integers");
    }
    if (n < 1 || n > kIgrfMaxDegree) {
      failLine(line_no, "degree " + std::to_string(n) + " outside [1, " +
                            std::to_string(kIgrfMaxDegree) + "]");
    }
    if (m < (is_g ? 0 : 1) || m > n) {
      failLine(line_no, "order " + std::to_string(m) + " invalid for " + tokens[0] + " of degree " +
                            std::to_string(n));
    }
    const size_t expected = 3 + epochs_.size() + 1;
    if (tokens.size() != expected) {
      failLine(line_no, "expected " + std::to_string(expected) + " fields, found " +
                            std::to_string(tokens.size()));
    }
    const int k = igrfIndex(n, m);
    std::array<bool, kIgrfCoefficientCount>& seen = is_g ? seen_g_ : seen_h_;
    if (seen[k]) {
      failLine(line_no, "duplicate coefficient " + tokens[0] + " " + tokens[1] + " " + tokens[2]);
    }
    seen[k] = true;
    if (g_T_.empty()) {
      g_T_.resize(epochs_.size(), std::array<double, kIgrfCoefficientCount>{});
      h_T_.resize(epochs_.size(), std::array<double, kIgrfCoefficientCount>{});
    }
    for (size_t e = 0; e <= epochs_.size(); ++e) {
      double v = 0.0;
      if (!parseDouble(tokens[3 + e], &v)) failLine(line_no, "bad number '" + tokens[3 + e] + "'");
      v *= kNanoTeslaToTesla;
      if (e < epochs_.size()) {
        (is_g ? g_T_ : h_T_)[e][k] = v;
      } else {
        (is_g ? g_sv_ : h_sv_)[k] = v;
      }
    }
    max_degree_ = std::max(max_degree_, n);
  }

  void checkComplete() const {
    if (epochs_.empty()) failFile("no 'g/h n m' epoch header");
    if (max_degree_ == 0) failFile("no coefficient rows");
    for (int n = 1; n <= max_degree_; ++n) {
      for (int m = 0; m <= n; ++m) {
        const int k = igrfIndex(n, m);
        if (!seen_g_[k]) {
          failFile("missing g " + std::to_string(n) + " " + std::to_string(m));
        }
        if (m > 0 && !seen_h_[k]) {
          failFile("missing h " + std::to_string(n) + " " + std::to_string(m));
        }
      }
    }
  }

  std::string path_;
  std::vector<double> epochs_;
  double valid_until_ = 0.0;
  int max_degree_ = 0;
  std::vector<std::array<double, kIgrfCoefficientCount>> g_T_;
  std::vector<std::array<double, kIgrfCoefficientCount>> h_T_;
  std::array<double, kIgrfCoefficientCount> g_sv_{};
  std::array<double, kIgrfCoefficientCount> h_sv_{};
  std::array<bool, kIgrfCoefficientCount> seen_g_{};
  std::array<bool, kIgrfCoefficientCount> seen_h_{};
};

}  // namespace

IgrfModel IgrfModel::fromFile(const std::string& path, double reference_radius_m) {
  if (!(reference_radius_m > 0.0) || !std::isfinite(reference_radius_m)) {
    std::ostringstream os;
    os << "IgrfModel: reference_radius_m must be positive and finite, got " << reference_radius_m;
    throw std::invalid_argument(os.str());
  }
  std::ifstream in(path);
  if (!in) throw ConfigError("IGRF coefficient file '" + path + "': cannot be opened for reading");

  TableParser parser(path);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> tokens = splitWhitespace(line);
    if (tokens.empty() || tokens[0][0] == '#' || tokens[0] == "c/s") continue;
    if (tokens[0] == "g/h") {
      parser.parseEpochHeader(tokens, line_no);
    } else if (tokens[0] == "g" || tokens[0] == "h") {
      parser.parseRow(tokens, line_no);
    } else {
      parser.failLine(line_no, "unrecognised line starting with '" + tokens[0] + "'");
    }
  }
  if (in.bad()) parser.failFile("read error");
  parser.checkComplete();

  IgrfModel model;
  model.reference_radius_m_ = reference_radius_m;
  model.max_degree_ = parser.max_degree_;
  model.epochs_ = parser.epochs_;
  model.valid_until_ = parser.valid_until_;
  model.g_T_ = parser.g_T_;
  model.h_T_ = parser.h_T_;
  model.g_sv_T_yr_ = parser.g_sv_;
  model.h_sv_T_yr_ = parser.h_sv_;
  model.initRecursionConstants();
  return model;
}

void IgrfModel::initRecursionConstants() {
  // Schmidt semi-normalised functions (no Condon-Shortley phase):
  //   P_n^n = sqrt((2n-1)/(2n)) sin(theta) P_{n-1}^{n-1}  (n >= 2),  P_1^1 = sin(theta),
  //   P_n^m = [(2n-1) cos(theta) P_{n-1}^m - sqrt((n-1)^2 - m^2) P_{n-2}^m] / sqrt(n^2 - m^2).
  sectoral_k_[0] = 0.0;
  sectoral_k_[1] = 1.0;
  for (int n = 2; n <= kIgrfMaxDegree; ++n) {
    sectoral_k_[n] = std::sqrt((2.0 * n - 1.0) / (2.0 * n));
  }
  for (int n = 1; n <= kIgrfMaxDegree; ++n) {
    for (int m = 0; m < n; ++m) {
      const double denom = std::sqrt(static_cast<double>(n * n - m * m));
      rec_a_[igrfIndex(n, m)] = (2.0 * n - 1.0) / denom;
      rec_b_[igrfIndex(n, m)] = std::sqrt(static_cast<double>((n - 1) * (n - 1) - m * m)) / denom;
    }
  }
}

IgrfCoefficients IgrfModel::coefficientsAt(double decimal_year, int degree) const {
  if (degree < 1 || degree > max_degree_) {
    throw std::invalid_argument("IgrfModel::coefficientsAt: degree must be in [1, " +
                                std::to_string(max_degree_) + "], got " + std::to_string(degree));
  }
  if (!(decimal_year >= epochs_.front() && decimal_year <= valid_until_)) {
    std::ostringstream os;
    os << std::setprecision(10) << "IgrfModel::coefficientsAt: decimal year " << decimal_year
       << " outside the model validity [" << epochs_.front() << ", " << valid_until_ << "]";
    throw std::out_of_range(os.str());
  }
  IgrfCoefficients c;
  c.degree = degree;
  c.decimal_year = decimal_year;
  const int last_slot = igrfIndex(degree, degree);
  if (decimal_year >= epochs_.back()) {
    const double dt_yr = decimal_year - epochs_.back();
    const auto& g = g_T_.back();
    const auto& h = h_T_.back();
    for (int k = 1; k <= last_slot; ++k) {
      c.g_T[k] = g[k] + g_sv_T_yr_[k] * dt_yr;
      c.h_T[k] = h[k] + h_sv_T_yr_[k] * dt_yr;
    }
    return c;
  }
  const size_t i = static_cast<size_t>(
      std::upper_bound(epochs_.begin(), epochs_.end(), decimal_year) - epochs_.begin() - 1);
  const double w = (decimal_year - epochs_[i]) / (epochs_[i + 1] - epochs_[i]);
  for (int k = 1; k <= last_slot; ++k) {
    c.g_T[k] = (1.0 - w) * g_T_[i][k] + w * g_T_[i + 1][k];
    c.h_T[k] = (1.0 - w) * h_T_[i][k] + w * h_T_[i + 1][k];
  }
  return c;
}

Vec3 IgrfModel::synthesize(const IgrfCoefficients& c, double r_m, double cos_theta,
                           double sin_theta, double cos_phi, double sin_phi) const {
  // B = -grad V, V = a sum_n (a/r)^(n+1) sum_m (g cos(m phi) + h sin(m phi)) P_n^m(theta):
  //   B_r     =  sum (n+1) (a/r)^(n+2) (g cos + h sin) P
  //   B_theta = -sum (a/r)^(n+2) (g cos + h sin) dP/dtheta
  //   B_phi   =  sum (a/r)^(n+2) m (g sin - h cos) P / sin(theta)
  // evaluated column by column (fixed m, increasing n) so nothing is stored.
  const int degree = c.degree;
  const double ratio = reference_radius_m_ / r_m;
  std::array<double, kIgrfMaxDegree + 1> ratio_pow;  // (a/r)^(n+2)
  ratio_pow[0] = ratio * ratio;
  for (int n = 1; n <= degree; ++n) ratio_pow[n] = ratio_pow[n - 1] * ratio;

  const bool at_pole = std::abs(sin_theta) < kPoleSinThreshold;
  double b_r = 0.0;
  double b_theta = 0.0;
  double b_phi_sum = 0.0;
  double p_mm = 1.0;  // P_m^m
  double dp_mm = 0.0;
  double cos_m = 1.0;  // cos(m phi)
  double sin_m = 0.0;
  for (int m = 0; m <= degree; ++m) {
    if (m > 0) {
      const double k = sectoral_k_[m];
      const double dp_next = k * (cos_theta * p_mm + sin_theta * dp_mm);
      p_mm = k * sin_theta * p_mm;
      dp_mm = dp_next;
      const double cos_next = cos_m * cos_phi - sin_m * sin_phi;
      sin_m = sin_m * cos_phi + cos_m * sin_phi;
      cos_m = cos_next;
    }
    double p = p_mm;  // P_n^m for the current n
    double dp = dp_mm;
    double p_prev = 0.0;  // P_{n-1}^m
    double dp_prev = 0.0;
    for (int n = m; n <= degree; ++n) {
      if (n > m) {
        const int k = igrfIndex(n, m);
        const double p_next = rec_a_[k] * cos_theta * p - rec_b_[k] * p_prev;
        const double dp_next = rec_a_[k] * (cos_theta * dp - sin_theta * p) - rec_b_[k] * dp_prev;
        p_prev = p;
        dp_prev = dp;
        p = p_next;
        dp = dp_next;
      }
      if (n == 0) continue;
      const int k = igrfIndex(n, m);
      const double g = c.g_T[k];
      const double h = c.h_T[k];
      const double rp = ratio_pow[n];
      const double gh_cos = g * cos_m + h * sin_m;
      b_r += (n + 1) * rp * gh_cos * p;
      b_theta -= rp * gh_cos * dp;
      if (m > 0) {
        const double p_over_sin_part = at_pole ? dp / cos_theta : p;
        b_phi_sum += m * rp * (g * sin_m - h * cos_m) * p_over_sin_part;
      }
    }
  }
  const double b_phi = at_pole ? b_phi_sum : b_phi_sum / sin_theta;
  return Vec3(b_r, b_theta, b_phi);
}

Vec3 IgrfModel::fieldSpherical(const IgrfCoefficients& c, double r_m, double colat_rad,
                               double lon_rad) const {
  if (!(r_m > 0.0)) throw std::invalid_argument("IgrfModel::fieldSpherical: r_m must be positive");
  return synthesize(c, r_m, std::cos(colat_rad), std::sin(colat_rad), std::cos(lon_rad),
                    std::sin(lon_rad));
}

Vec3 IgrfModel::fieldNed(const IgrfCoefficients& c, double r_m, double geocentric_lat_rad,
                         double lon_rad) const {
  if (!(r_m > 0.0)) throw std::invalid_argument("IgrfModel::fieldNed: r_m must be positive");
  // colatitude = pi/2 - latitude: cos(colat) = sin(lat), sin(colat) = cos(lat).
  const Vec3 b = synthesize(c, r_m, std::sin(geocentric_lat_rad), std::cos(geocentric_lat_rad),
                            std::cos(lon_rad), std::sin(lon_rad));
  return Vec3(-b.y(), b.z(), -b.x());
}

Vec3 IgrfModel::fieldEcef(const IgrfCoefficients& c, const Vec3& r_E_m) const {
  const double r = r_E_m.norm();
  if (!(r > 0.0)) throw std::invalid_argument("IgrfModel::fieldEcef: r_E_m must not be zero");
  const double rho = std::sqrt(r_E_m.x() * r_E_m.x() + r_E_m.y() * r_E_m.y());
  const double cos_theta = r_E_m.z() / r;
  const double sin_theta = rho / r;
  // On the polar axis the longitude is arbitrary; phi = 0 keeps the basis consistent.
  const double cos_phi = rho > 0.0 ? r_E_m.x() / rho : 1.0;
  const double sin_phi = rho > 0.0 ? r_E_m.y() / rho : 0.0;
  const Vec3 b = synthesize(c, r, cos_theta, sin_theta, cos_phi, sin_phi);
  // e_r = [s c_p, s s_p, c], e_theta = [c c_p, c s_p, -s], e_phi = [-s_p, c_p, 0].
  const double b_rho = b.x() * sin_theta + b.y() * cos_theta;  // component along [c_p, s_p, 0]
  return Vec3(b_rho * cos_phi - b.z() * sin_phi, b_rho * sin_phi + b.z() * cos_phi,
              b.x() * cos_theta - b.y() * sin_theta);
}

double decimalYearFromJd(double jd1, double jd2) {
  int year = 0;
  int month = 0;
  int day = 0;
  double fraction_of_day = 0.0;
  if (!std::isfinite(jd1) || !std::isfinite(jd2) ||
      eraJd2cal(jd1, jd2, &year, &month, &day, &fraction_of_day) != 0) {
    std::ostringstream os;
    os << std::setprecision(15) << "decimalYearFromJd: Julian date " << jd1 << " + " << jd2
       << " cannot be converted to a calendar date";
    throw std::out_of_range(os.str());
  }
  double mjd0 = 0.0;
  double mjd_day = 0.0;
  double mjd_jan1 = 0.0;
  double mjd_next_jan1 = 0.0;
  eraCal2jd(year, month, day, &mjd0, &mjd_day);
  eraCal2jd(year, 1, 1, &mjd0, &mjd_jan1);
  eraCal2jd(year + 1, 1, 1, &mjd0, &mjd_next_jan1);
  return year + (mjd_day - mjd_jan1 + fraction_of_day) / (mjd_next_jan1 - mjd_jan1);
}

}  // namespace adcs
