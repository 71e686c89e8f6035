#include "cubesat_adcs/core/plant/star_tracker.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("StarTrackerModel: " + what);
}

/// Angle between two non-zero vectors, accurate at small and large angles [rad].
double angleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// Small-angle error matrix of report eq. (11) from the three error angles b.
Mat3 smallAngleError(const Vec3& b) {
  Mat3 A_err;
  A_err << 1.0, -b.x(), b.y(), b.x(), 1.0, -b.z(), -b.y(), b.z(), 1.0;
  return A_err;
}

}  // namespace

StarTrackerModel::StarTrackerModel(const StarTrackerParams& params, std::uint64_t run_seed)
    : params_(params), random_(makeGenerator(run_seed, "star_tracker")) {
  try {
    validate(params);
  } catch (const std::invalid_argument& e) {
    require(false, e.what());
  }
}

StarTrackerMeasurement StarTrackerModel::measure(const Mat3& A_BN_true, const Vec3& sun_dir_N,
                                                 const Vec3& r_N_m) {
  if (!A_BN_true.allFinite()) throw std::invalid_argument("StarTrackerModel: A_BN_true not finite");
  if (!sun_dir_N.allFinite() || sun_dir_N.norm() == 0.0) {
    throw std::invalid_argument("StarTrackerModel: sun_dir_N must be finite and non-zero");
  }
  if (!r_N_m.allFinite() || !(r_N_m.norm() > params_.earth_radius_m)) {
    throw std::invalid_argument("StarTrackerModel: r_N_m must be finite and outside the Earth");
  }

  StarTrackerMeasurement m;
  const Mat3 A_NS = A_BN_true.transpose() * params_.A_BS;
  for (int i = 0; i < kStarsPerSample; ++i) {
    // Report eq. (9): alpha_i ~ U[0, FOV/2] from the boresight, beta_i ~ U[0, 2 pi].
    const double alpha = params_.fov_half_angle_rad * random_.uniform();
    const double beta = kTwoPi * random_.uniform();
    const Vec3 v_S(std::cos(alpha), -std::sin(alpha) * std::cos(beta),
                   std::sin(alpha) * std::sin(beta));
    const double bx = params_.sigma_rad * random_.normal();
    const double by = params_.sigma_rad * random_.normal();
    const double bz = params_.sigma_rad * random_.normal();
    m.v_N[i] = A_NS * v_S;                                                             // eq. (10)
    m.s_B[i] = (params_.A_BS * smallAngleError(Vec3(bx, by, bz)) * v_S).normalized();  // (11)
  }

  const Vec3 boresight = boresight_B();
  const Vec3 sun_B = A_BN_true * sun_dir_N;
  m.sun_in_fov = angleBetween(boresight, sun_B) < params_.sun_exclusion_half_angle_rad;

  const double r_m = r_N_m.norm();
  const Vec3 earth_B = -(A_BN_true * r_N_m);
  const double earth_angular_radius = std::asin(params_.earth_radius_m / r_m);
  m.earth_in_fov =
      angleBetween(boresight, earth_B) < earth_angular_radius + params_.earth_limb_margin_rad;

  m.valid = !blackout_ && !m.sun_in_fov && !(params_.earth_limb_exclusion && m.earth_in_fov);
  if (!m.valid) {
    m.v_N.fill(Vec3::Zero());
    m.s_B.fill(Vec3::Zero());
  }
  return m;
}

}  // namespace adcs
