#include "cubesat_adcs/core/common/frames.h"

#include <stdexcept>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {

// DCM A_XN whose rows are frame X's unit axes in N components.
Mat3 fromAxes(const Vec3& x_N, const Vec3& y_N, const Vec3& z_N) {
  Mat3 A;
  A.row(0) = x_N.transpose();
  A.row(1) = y_N.transpose();
  A.row(2) = z_N.transpose();
  return A;
}

}  // namespace

Mat3 A_EN(double gmst_rad) { return R3(gmst_rad); }

Mat3 A_LN(const Vec3& r_N, const Vec3& v_N) {
  const Vec3 h = r_N.cross(v_N);
  if (!(h.norm() > 0.0)) throw std::invalid_argument("A_LN: position parallel to velocity");
  const Vec3 z = r_N.normalized();
  const Vec3 y = h.normalized();
  const Vec3 x = y.cross(z);
  return fromAxes(x, y, z);
}

Vec3 omega_LN_L(const Vec3& r_N, const Vec3& v_N) {
  const double r2 = r_N.squaredNorm();
  return Vec3(0.0, r_N.cross(v_N).norm() / r2, 0.0);
}

Mat3 A_SN(const Vec3& sun_dir_N, const Vec3& orbit_normal_N) {
  const Vec3 z = sun_dir_N.normalized();
  const Vec3 xr = orbit_normal_N.normalized().cross(z);
  if (!(xr.norm() > 1e-12)) throw std::invalid_argument("A_SN: Sun along the orbit normal");
  const Vec3 x = xr.normalized();
  const Vec3 y = z.cross(x);
  return fromAxes(x, y, z);
}

}  // namespace adcs
