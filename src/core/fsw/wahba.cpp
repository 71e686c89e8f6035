#include "cubesat_adcs/core/fsw/wahba.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace adcs {

namespace {

/// Two unit directions count as parallel (or anti-parallel) when the sine of their angle is
/// below this (0.2 arcsec): the rotation about them is then not observable.
constexpr double kParallelSine = 1e-6;
/// B has rank below 2 when its second singular value is below this fraction of the first.
constexpr double kRankTolerance = 1e-14;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("solveWahba: " + what);
}

/// True when at least two of the (unit) directions are not parallel.
bool spansTwoDirections(const std::vector<Vec3>& u) {
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (std::size_t j = i + 1; j < u.size(); ++j) {
      if (u[i].cross(u[j]).norm() > kParallelSine) return true;
    }
  }
  return false;
}

std::vector<Vec3> normalized(const std::vector<Vec3>& u, const char* name) {
  std::vector<Vec3> out;
  out.reserve(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double n = u[i].norm();
    if (!u[i].allFinite() || !(n > 0.0)) {
      fail(std::string(name) + "[" + std::to_string(i) + "] must be finite and non-zero");
    }
    out.push_back(u[i] / n);
  }
  return out;
}

void checkSizes(const std::vector<Vec3>& s_B, const std::vector<Vec3>& v_N,
                const std::vector<double>& weights) {
  if (s_B.size() != v_N.size() || s_B.size() != weights.size()) {
    fail("s_B, v_N and weights must have the same size");
  }
  if (s_B.size() < 2) fail("at least two vector pairs are needed");
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || !(weights[i] > 0.0)) {
      fail("weights[" + std::to_string(i) + "] must be positive and finite");
    }
  }
}

Mat3 profileOfUnit(const std::vector<Vec3>& s_B, const std::vector<Vec3>& v_N,
                   const std::vector<double>& weights) {
  Mat3 B = Mat3::Zero();
  for (std::size_t i = 0; i < s_B.size(); ++i) B += weights[i] * s_B[i] * v_N[i].transpose();
  return B;
}

}  // namespace

Mat3 attitudeProfileMatrix(const std::vector<Vec3>& s_B, const std::vector<Vec3>& v_N,
                           const std::vector<double>& weights) {
  checkSizes(s_B, v_N, weights);
  return profileOfUnit(normalized(s_B, "s_B"), normalized(v_N, "v_N"), weights);
}

Mat3 attitudeFromProfileMatrix(const Mat3& B) {
  if (!B.allFinite()) fail("B must be finite");
  const Eigen::JacobiSVD<Mat3> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 S = svd.singularValues();
  if (!(S(0) > 0.0) || !(S(1) > kRankTolerance * S(0))) {
    fail("degenerate geometry: B has rank below 2");
  }
  const Mat3& U = svd.matrixU();
  const Mat3& V = svd.matrixV();
  // docs/model.md "Attitude determination": A = U diag(1, 1, det U det V) V^T, a proper
  // rotation even when U V^T is a reflection.
  const Vec3 d(1.0, 1.0, U.determinant() * V.determinant() < 0.0 ? -1.0 : 1.0);
  return U * d.asDiagonal() * V.transpose();
}

Mat3 solveWahba(const std::vector<Vec3>& s_B, const std::vector<Vec3>& v_N,
                const std::vector<double>& weights) {
  checkSizes(s_B, v_N, weights);
  const std::vector<Vec3> s = normalized(s_B, "s_B");
  const std::vector<Vec3> v = normalized(v_N, "v_N");
  if (!spansTwoDirections(s) || !spansTwoDirections(v)) {
    fail("degenerate geometry: fewer than two non-parallel directions");
  }
  return attitudeFromProfileMatrix(profileOfUnit(s, v, weights));
}

}  // namespace adcs
