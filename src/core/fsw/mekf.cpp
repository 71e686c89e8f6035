#include "cubesat_adcs/core/fsw/mekf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {

/// Tolerance on the norm of an input unit vector and on the orthonormality of an input DCM.
constexpr double kUnitTolerance = 1e-6;
/// Orthonormality defect of the attitude above which it is re-orthonormalised.
constexpr double kOrthoDefect = 1e-13;

bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
bool finitePositive(double x) { return std::isfinite(x) && x > 0.0; }
bool openUnitInterval(double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; }

void checkUnit(const Vec3& u, const char* name, int i) {
  if (!u.allFinite() || std::abs(u.norm() - 1.0) > kUnitTolerance) {
    throw std::invalid_argument(std::string("Mekf::update: ") + name + "[" + std::to_string(i) +
                                "] must be a finite unit vector");
  }
}

/// P(X > x) for X ~ chi-square with 2k dof: the Poisson sum e^-y sum_{j<k} y^j / j!, y = x/2.
double chiSquareEvenTail(double x, int k) {
  if (x <= 0.0) return 1.0;
  const double y = 0.5 * x;
  double tail = 0.0;
  for (int j = 0; j < k; ++j) tail += std::exp(-y + j * std::log(y) - std::lgamma(j + 1.0));
  return tail;
}

}  // namespace

const ParamTable<MekfParams>& mekfParamTable() {
  using P = MekfParams;
  // The filter needs a positive star noise (its measurement covariance is inverted); the
  // sensor model itself may be perfect (sensors/star_tracker/accuracy_deg >= 0).
  static const ParamTable<P> table{
      "MekfParams",
      {{nullptr, "gyro_arw_rad_sqrt_s", &P::gyro_arw_rad_sqrt_s, units::si("rad/sqrt(s)"),
        Bounds::nonNegative(), "gyro angle random walk sigma_v"},
       {nullptr, "gyro_rrw_rad_s_sqrt_s", &P::gyro_rrw_rad_s_sqrt_s, units::si("rad/s/sqrt(s)"),
        Bounds::nonNegative(), "gyro rate random walk sigma_u"},
       {nullptr, "star_sigma_rad", &P::star_sigma_rad, units::si("rad"), Bounds::positive(),
        "tangential 1-sigma per axis of each star direction"},
       {"initial_attitude_sigma_deg", "initial_attitude_sigma_rad", &P::initial_attitude_sigma_rad,
        units::deg(), Bounds::positive(), "P0 attitude 1-sigma per BODY axis"},
       {"initial_bias_sigma_deg_h", "initial_bias_sigma_rad_s", &P::initial_bias_sigma_rad_s,
        units::degPerH(), Bounds::positive(), "P0 bias 1-sigma per BODY axis"},
       {"gate_probability", "gate_probability", &P::gate_probability, units::si("-"),
        Bounds::open(0.0, 1.0), "chi-square (6 dof) probability of the per-sample NIS gate"},
       {"change_consecutive_rejections", "change_consecutive_rejections",
        &P::change_consecutive_rejections, Bounds::integers(2, std::numeric_limits<int>::max()),
        "consecutive gated samples that mean a bias change"},
       {"change_window_samples", "change_window_samples", &P::change_window_samples,
        Bounds::integers(1, kMaxChangeWindowSamples),
        "sliding window of accepted-sample NIS values [samples]"},
       {"change_window_probability", "change_window_probability", &P::change_window_probability,
        units::si("-"), Bounds::open(0.0, 1.0),
        "chi-square (6 N dof) probability of the window's NIS sum bound"},
       {"change_bias_sigma_deg_s", "change_bias_sigma_rad_s", &P::change_bias_sigma_rad_s,
        units::degPerS(), Bounds::positive(), "bias 1-sigma added on a detected change"},
       {"change_attitude_sigma_deg", "change_attitude_sigma_rad", &P::change_attitude_sigma_rad,
        units::deg(), Bounds::nonNegative(), "attitude 1-sigma added on a detected change"}}};
  return table;
}

void validate(const MekfParams& p) { validateFields(mekfParamTable(), p); }

double chiSquareQuantile(double probability, int dof) {
  if (!openUnitInterval(probability)) {
    throw std::invalid_argument("chiSquareQuantile: probability must be in (0, 1)");
  }
  if (dof <= 0 || dof % 2 != 0) {
    throw std::invalid_argument("chiSquareQuantile: dof must be even and positive");
  }
  const int k = dof / 2;
  const double tail = 1.0 - probability;
  double lo = 0.0, hi = 2.0 * dof + 10.0;
  while (chiSquareEvenTail(hi, k) > tail) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareEvenTail(mid, k) > tail ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Mekf::Mekf(const MekfParams& params) : params_(params) {
  validate(params);
  gate_bound_ = chiSquareQuantile(params.gate_probability, 2 * kStarsPerSample);
  window_sum_bound_ = chiSquareQuantile(params.change_window_probability,
                                        2 * kStarsPerSample * params.change_window_samples);
  window_.assign(params.change_window_samples, 0.0);
}

void Mekf::initialize(const Mat3& A_BN, const Vec3& bias_B_rad_s, double attitude_sigma_rad,
                      double bias_sigma_rad_s) {
  if (!A_BN.allFinite() || !isRotation(A_BN, kUnitTolerance)) {
    throw std::invalid_argument("Mekf::initialize: A_BN must be a rotation matrix");
  }
  if (!bias_B_rad_s.allFinite()) {
    throw std::invalid_argument("Mekf::initialize: bias_B_rad_s must be finite");
  }
  if (!finitePositive(attitude_sigma_rad)) {
    throw std::invalid_argument("Mekf::initialize: attitude_sigma_rad must be positive");
  }
  if (!finitePositive(bias_sigma_rad_s)) {
    throw std::invalid_argument("Mekf::initialize: bias_sigma_rad_s must be positive");
  }
  reset();
  A_BN_ = orthonormalize(A_BN);
  bias_B_ = bias_B_rad_s;
  P_.topLeftCorner<3, 3>() = attitude_sigma_rad * attitude_sigma_rad * Mat3::Identity();
  P_.bottomRightCorner<3, 3>() = bias_sigma_rad_s * bias_sigma_rad_s * Mat3::Identity();
  initialized_ = true;
}

void Mekf::initialize(const Mat3& A_BN, const Vec3& bias_B_rad_s) {
  initialize(A_BN, bias_B_rad_s, params_.initial_attitude_sigma_rad,
             params_.initial_bias_sigma_rad_s);
}

void Mekf::reset() {
  initialized_ = false;
  A_BN_ = Mat3::Identity();
  bias_B_ = Vec3::Zero();
  P_ = Mat6::Zero();
  accepted_ = rejected_ = changes_ = 0;
  last_nis_ = 0.0;
  consecutive_rejections_ = 0;
  time_since_update_s_ = 0.0;
  std::fill(window_.begin(), window_.end(), 0.0);
  window_next_ = window_fill_ = 0;
  window_sum_ = 0.0;
}

void Mekf::requireInitialized(const char* what) const {
  if (!initialized_) throw std::logic_error(std::string("Mekf::") + what + ": not initialized");
}

void Mekf::propagate(const Vec3& omega_gyro_B_rad_s, double dt_s) {
  requireInitialized("propagate");
  if (!omega_gyro_B_rad_s.allFinite()) {
    throw std::invalid_argument("Mekf::propagate: omega_gyro_B_rad_s must be finite");
  }
  if (!finiteNonNegative(dt_s)) {
    throw std::invalid_argument("Mekf::propagate: dt_s must be finite and not negative");
  }
  if (dt_s == 0.0) return;

  // Error dynamics x_dot = F x + G n with F = [-[w x], -I; 0, 0]. Exact transition for w held:
  // Phi11 = exp(-[w x] dt) (the DCM step itself), Phi12 = -int_0^dt exp(-[w x] s) ds
  //       = -dt I + (1 - cos th) / |w|^2 [w x] - (th - sin th) / |w|^3 [w x]^2, th = |w| dt.
  const Vec3 w = omega_gyro_B_rad_s - bias_B_;
  const Mat3 Phi11 = propagateDcm(Mat3::Identity(), w, dt_s);
  const double w_norm = w.norm();
  const double th = w_norm * dt_s;
  double c1, c2;
  if (th < 1e-2) {  // Taylor series, truncation below 1e-17 relative
    const double th2 = th * th;
    c1 = dt_s * dt_s * (0.5 - th2 / 24.0 + th2 * th2 / 720.0);
    c2 = dt_s * dt_s * dt_s * (1.0 / 6.0 - th2 / 120.0 + th2 * th2 / 5040.0);
  } else {
    c1 = (1.0 - std::cos(th)) / (w_norm * w_norm);
    c2 = (th - std::sin(th)) / (w_norm * w_norm * w_norm);
  }
  const Mat3 W = skew(w);
  Mat6 Phi = Mat6::Identity();
  Phi.topLeftCorner<3, 3>() = Phi11;
  Phi.topRightCorner<3, 3>() = -dt_s * Mat3::Identity() + c1 * W - c2 * W * W;

  // Discrete process noise of n_v (ARW) and n_u (RRW), Crassidis & Junkins closed form.
  const double sv2 = params_.gyro_arw_rad_sqrt_s * params_.gyro_arw_rad_sqrt_s;
  const double su2 = params_.gyro_rrw_rad_s_sqrt_s * params_.gyro_rrw_rad_s_sqrt_s;
  const double q_att = sv2 * dt_s + su2 * dt_s * dt_s * dt_s / 3.0;
  const double q_cross = -0.5 * su2 * dt_s * dt_s;  // sign: dtheta_dot has -db
  const double q_bias = su2 * dt_s;

  A_BN_ = Phi11 * A_BN_;
  Mat6 P = Phi * P_ * Phi.transpose();
  for (int i = 0; i < 3; ++i) {
    P(i, i) += q_att;
    P(i + 3, i + 3) += q_bias;
    P(i, i + 3) += q_cross;
    P(i + 3, i) += q_cross;
  }
  P_ = 0.5 * (P + P.transpose());
  time_since_update_s_ += dt_s;
}

Mekf::StarInformation Mekf::starInformation(const StarSet& s_B, const StarSet& v_N) const {
  // Per star, b = A v is the predicted direction and the residual is r = E^T s in a basis E of
  // the plane normal to b (2 dof; E^T b = 0); s = (I - [dtheta x]) b = b + [b x] dtheta gives
  // H = E^T [b x]. Everything the batch update needs is basis-free: H^T H = I - b b^T,
  // H^T r = s x b and r^T r = |b x s|^2. With R = sigma^2 I they add up to the information F
  // and the score g of the sample about dtheta, and the 6-dof NIS r^T S^-1 r.
  StarInformation info;
  for (int i = 0; i < kStarsPerSample; ++i) {
    const Vec3 b = (A_BN_ * v_N[i]).normalized();
    const Vec3 s = s_B[i].normalized();
    info.F += Mat3::Identity() - b * b.transpose();
    info.g += s.cross(b);
    info.rr += b.cross(s).squaredNorm();
  }
  const double inv_var = 1.0 / (params_.star_sigma_rad * params_.star_sigma_rad);
  info.F *= inv_var;
  info.g *= inv_var;
  info.rr *= inv_var;
  return info;
}

double Mekf::gatedNis(const StarInformation& info, Mat3* M) const {
  // Woodbury with S = H P_aa H^T + R: H^T S^-1 = M H^T R^-1, M = (I + F P_aa)^-1, so
  // NIS = r^T R^-1 r - g^T P_aa M g and the correction is dx = P[:, att] M g.
  *M = (Mat3::Identity() + info.F * P_.topLeftCorner<3, 3>()).inverse();
  return std::max(info.rr - info.g.dot(P_.topLeftCorner<3, 3>() * (*M * info.g)),
                  0.0);  // >= 0 but rounding
}

void Mekf::correct(const StarInformation& info, const Mat3& M) {
  // Joseph form P <- (I - K H) P (I - K H)^T + K R K^T with K H = U M F J and
  // K R K^T = U M F M^T U^T, U = P[:, att] (6x3), J = [I 0] (the bias columns of H are zero).
  const Eigen::Matrix<double, 6, 3> U = P_.leftCols<3>();
  const Mat3 G = M * info.F;
  const Vec6 dx = U * (M * info.g);
  Mat6 T = Mat6::Identity();
  T.leftCols<3>() -= U * G;
  const Mat6 P = T * P_ * T.transpose() + U * (G * M.transpose()) * U.transpose();
  P_ = 0.5 * (P + P.transpose());

  // Multiplicative reset: A <- exp(-[dtheta x]) A (propagateDcm with phi = dtheta), b += db. Both
  // factors are rotations to rounding; the SVD re-orthonormalisation runs once the defect has
  // grown above kOrthoDefect.
  A_BN_ = propagateDcm(A_BN_, dx.head<3>(), 1.0);
  if ((A_BN_ * A_BN_.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() > kOrthoDefect) {
    A_BN_ = orthonormalize(A_BN_);
  }
  bias_B_ += dx.tail<3>();
}

bool Mekf::update(const StarSet& s_B, const StarSet& v_N) {
  requireInitialized("update");
  for (int i = 0; i < kStarsPerSample; ++i) {
    checkUnit(s_B[i], "s_B", i);
    checkUnit(v_N[i], "v_N", i);
  }
  const StarInformation info = starInformation(s_B, v_N);
  Mat3 M;
  double nis = gatedNis(info, &M);
  bool changed = false;
  if (nis > gate_bound_ && consecutive_rejections_ + 1 >= params_.change_consecutive_rejections) {
    // Several consecutive gated samples: a change of the gyro bias, not an outlier. This sample's
    // own attitude fix F^-1 g (regularised for degenerate geometry) scales the inflation.
    absorbChange((info.F + 1e-12 * info.F.trace() * Mat3::Identity()).inverse() * info.g);
    changed = true;
    nis = gatedNis(info, &M);
  }
  last_nis_ = nis;
  if (nis > gate_bound_) {
    ++rejected_;
    ++consecutive_rejections_;
    return false;
  }
  correct(info, M);
  ++accepted_;
  consecutive_rejections_ = 0;
  time_since_update_s_ = 0.0;

  if (!changed) {
    pushWindow(nis);
    // Persistently high but gated-in innovations: a change too small to trip the gate.
    if (window_fill_ == params_.change_window_samples && window_sum_ > window_sum_bound_) {
      absorbChange(Vec3::Zero());
    }
  }
  return true;
}

void Mekf::absorbChange(const Vec3& dtheta_rad) {
  // At least the configured sigmas; more if the sample shows a larger attitude error, which then
  // also bounds the bias change from below by |dtheta| / (time since the last accepted update).
  const double e2 = dtheta_rad.squaredNorm();
  const double sa2 =
      std::max(params_.change_attitude_sigma_rad * params_.change_attitude_sigma_rad, e2);
  double sb2 = params_.change_bias_sigma_rad_s * params_.change_bias_sigma_rad_s;
  if (time_since_update_s_ > 0.0) {
    sb2 = std::max(sb2, e2 / (time_since_update_s_ * time_since_update_s_));
  }
  P_.topLeftCorner<3, 3>() += sa2 * Mat3::Identity();
  P_.bottomRightCorner<3, 3>() += sb2 * Mat3::Identity();
  ++changes_;
  consecutive_rejections_ = 0;
  window_next_ = window_fill_ = 0;
  window_sum_ = 0.0;
}

void Mekf::pushWindow(double nis) {
  const int n = params_.change_window_samples;
  if (window_fill_ == n) {
    window_sum_ -= window_[window_next_];
  } else {
    ++window_fill_;
  }
  window_[window_next_] = nis;
  window_next_ = (window_next_ + 1) % n;
  // Re-add from scratch once per lap so that rounding of the running sum cannot accumulate.
  if (window_next_ == 0) {
    window_sum_ = std::accumulate(window_.begin(), window_.begin() + window_fill_, 0.0);
  } else {
    window_sum_ += nis;
  }
}

double Mekf::windowMeanNis() const { return window_fill_ > 0 ? window_sum_ / window_fill_ : 0.0; }

FarrenkopfSigmas farrenkopfSteadyState(double sigma_n_rad, double sigma_v_rad_sqrt_s,
                                       double sigma_u_rad_s_sqrt_s, double dt_s) {
  if (!finitePositive(sigma_n_rad)) {
    throw std::invalid_argument("farrenkopfSteadyState: sigma_n_rad must be positive");
  }
  if (!finiteNonNegative(sigma_v_rad_sqrt_s)) {
    throw std::invalid_argument("farrenkopfSteadyState: sigma_v_rad_sqrt_s must not be negative");
  }
  if (!finiteNonNegative(sigma_u_rad_s_sqrt_s)) {
    throw std::invalid_argument("farrenkopfSteadyState: sigma_u_rad_s_sqrt_s must not be negative");
  }
  if (!finitePositive(dt_s)) {
    throw std::invalid_argument("farrenkopfSteadyState: dt_s must be positive");
  }
  // Normalised by sigma_n^2 with the bias in units of sigma_n / dt: Phi = [1 -1; 0 1], R = 1,
  // Q = [S_v^2 + S_u^2/3, -S_u^2/2; -S_u^2/2, S_u^2]. With pre-update p11 = xi^2 - 1 the DARE
  // reduces to z^2 - S_u z - (4 + S_v^2 - S_u^2/6) = 0 in z = xi + 1/xi; then
  // p11+ = 1 - 1/xi^2, p22+ = S_u (xi - 1/xi) - S_u^2/2, p22- = p22+ + S_u^2.
  const double Su = sigma_u_rad_s_sqrt_s * dt_s * std::sqrt(dt_s) / sigma_n_rad;
  const double Sv = sigma_v_rad_sqrt_s * std::sqrt(dt_s) / sigma_n_rad;
  const double z = 0.5 * Su + std::sqrt(4.0 + Sv * Sv + Su * Su / 12.0);
  const double root = std::sqrt(std::max(z * z - 4.0, 0.0));  // xi - 1/xi
  const double xi = 0.5 * (z + root);
  const double p22_post = std::max(Su * root - 0.5 * Su * Su, 0.0);
  FarrenkopfSigmas out;
  out.attitude_pre_rad = sigma_n_rad * std::sqrt(xi * xi - 1.0);
  out.attitude_post_rad = sigma_n_rad * std::sqrt(1.0 - 1.0 / (xi * xi));
  out.bias_pre_rad_s = sigma_n_rad / dt_s * std::sqrt(p22_post + Su * Su);
  out.bias_post_rad_s = sigma_n_rad / dt_s * std::sqrt(p22_post);
  return out;
}

Mat3 starAttitudeInformation(const StarSet& s_B, double star_sigma_rad) {
  if (!finitePositive(star_sigma_rad)) {
    throw std::invalid_argument("starAttitudeInformation: star_sigma_rad must be positive");
  }
  Mat3 F = Mat3::Zero();
  for (const Vec3& s : s_B) {
    const Vec3 u = s.normalized();
    F += Mat3::Identity() - u * u.transpose();
  }
  return F / (star_sigma_rad * star_sigma_rad);
}

StarAxisNoise expectedStarAxisNoise(double star_sigma_rad, double fov_half_angle_rad, int stars) {
  if (!finitePositive(star_sigma_rad)) {
    throw std::invalid_argument("expectedStarAxisNoise: star_sigma_rad must be positive");
  }
  if (!finitePositive(fov_half_angle_rad) || fov_half_angle_rad > 0.5 * kPi) {
    throw std::invalid_argument("expectedStarAxisNoise: fov_half_angle_rad must be in (0, pi/2]");
  }
  if (stars < 1) throw std::invalid_argument("expectedStarAxisNoise: stars must be positive");
  // alpha ~ U[0, a]: E[sin^2 alpha] = 1/2 - sin(2a) / (4a); azimuth uniform: E[cos^2 beta] = 1/2.
  const double a = fov_half_angle_rad;
  const double mean_sin2 = 0.5 - std::sin(2.0 * a) / (4.0 * a);
  StarAxisNoise out;
  out.cross_boresight_rad = star_sigma_rad / std::sqrt(stars * (1.0 - 0.5 * mean_sin2));
  out.about_boresight_rad = star_sigma_rad / std::sqrt(stars * mean_sin2);
  return out;
}

}  // namespace adcs
