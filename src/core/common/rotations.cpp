#include "cubesat_adcs/core/common/rotations.h"

#include <algorithm>
#include <cmath>

namespace adcs {

Mat3 R1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}

Mat3 R2(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}

Mat3 R3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

Mat3 orthonormalize(const Mat3& A) {
  Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

double rotationAngle(const Mat3& A) {
  const double c = std::clamp(0.5 * (A.trace() - 1.0), -1.0, 1.0);
  // acos loses precision near 0: use the skew part for small angles.
  const Vec3 v(A(1, 2) - A(2, 1), A(2, 0) - A(0, 2), A(0, 1) - A(1, 0));
  return std::atan2(0.5 * v.norm(), c);
}

double errorAngle(const Mat3& A_a, const Mat3& A_b) { return rotationAngle(A_a * A_b.transpose()); }

Mat3 propagateDcm(const Mat3& A_BN, const Vec3& omega_BN_B, double dt_s) {
  const Vec3 phi = omega_BN_B * dt_s;
  const double angle = phi.norm();
  if (angle == 0.0) return A_BN;
  // exp(-[phi x]) is the frame rotation by +angle about phi.
  const Eigen::AngleAxisd aa(-angle, phi / angle);
  return aa.toRotationMatrix() * A_BN;
}

bool isRotation(const Mat3& A, double tol) {
  return (A * A.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() < tol &&
         std::abs(A.determinant() - 1.0) < tol;
}

Eigen::Quaterniond orientationQuaternion(const Mat3& A_BN) {
  Eigen::Quaterniond q(Mat3(A_BN.transpose()));
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return q;
}

Mat3 dcmFromOrientation(const Eigen::Quaterniond& q_NB) {
  return q_NB.normalized().toRotationMatrix().transpose();
}

}  // namespace adcs
