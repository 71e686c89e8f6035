#include "cubesat_adcs/core/common/spacecraft.h"

#include <cmath>
#include <stdexcept>

namespace adcs {

namespace {

// Largest asymmetry |I_ij - I_ji| accepted as round-off, relative to max |I_ij|.
constexpr double kInertiaSymmetryRelativeTolerance = 1e-12;

}  // namespace

Vec3 principalMoments(const Mat3& inertia_B, const std::string& name) {
  if (!inertia_B.allFinite()) throw std::invalid_argument(name + " must be finite");
  if (!((inertia_B - inertia_B.transpose()).cwiseAbs().maxCoeff() <=
        kInertiaSymmetryRelativeTolerance * inertia_B.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument(name + " must be symmetric");
  }
  const Vec3 J = Eigen::SelfAdjointEigenSolver<Mat3>(inertia_B).eigenvalues();
  if (!(J(0) > 0.0)) throw std::invalid_argument(name + " must be positive definite");
  return J;
}

Spacecraft finalizeSpacecraft(Spacecraft sc) {
  if (!(sc.mass_kg > 0.0)) throw std::invalid_argument("spacecraft mass must be positive");
  const Vec3 J = principalMoments(sc.inertia_B, "spacecraft inertia");
  // Triangle inequality of principal moments: a physical mass distribution.
  if (J(0) + J(1) < J(2) * (1.0 - 1e-12)) {
    throw std::invalid_argument("spacecraft inertia violates the triangle inequality");
  }
  sc.inertia_inv_B = sc.inertia_B.inverse();
  if (!(sc.drag_coefficient > 0.0)) {
    throw std::invalid_argument("spacecraft drag_coefficient must be positive");
  }
  if (!(sc.dipole_noise_sigma_Am2 >= 0.0)) {
    throw std::invalid_argument("spacecraft dipole noise sigma must not be negative");
  }
  if (sc.dipole_noise_sigma_Am2 > 0.0 && !(sc.dipole_noise_tau_s > 0.0)) {
    throw std::invalid_argument("spacecraft dipole noise tau must be positive");
  }
  for (Surface& s : sc.surfaces) {
    if (!(s.area_m2 > 0.0)) {
      throw std::invalid_argument("surface " + s.name + ": area must be positive");
    }
    if (!(s.normal_B.norm() > 0.0)) {
      throw std::invalid_argument("surface " + s.name + ": zero normal");
    }
    if (s.rho_s < 0.0 || s.rho_d < 0.0 || s.rho_s + s.rho_d > 1.0) {
      throw std::invalid_argument("surface " + s.name +
                                  ": need rho_s, rho_d >= 0 and rho_s + rho_d <= 1");
    }
    s.normal_B.normalize();
    s.lever_B = s.position_G - sc.com_G;
  }
  return sc;
}

Spacecraft loadSpacecraft(const ParamReader& r) {
  Spacecraft sc;
  sc.mass_kg = r.positive("mass_kg");
  sc.dimensions_m = r.vec3("dimensions_m");
  if (!(sc.dimensions_m.minCoeff() > 0.0)) r.fail("dimensions_m", "all must be positive");
  sc.inertia_B = r.mat3("inertia_kgm2");
  sc.com_G = r.vec3("com_m");
  sc.drag_coefficient = r.positive("drag_coefficient");
  sc.residual_dipole_B = r.vec3("residual_dipole_am2");
  sc.dipole_noise_sigma_Am2 = r.nonNegative("dipole_noise_sigma_am2");
  sc.dipole_noise_tau_s = r.positive("dipole_noise_tau_s");
  const ParamReader surfaces = r.sub("surfaces");
  for (const std::string& name : r.children("surfaces")) {
    const ParamReader s = surfaces.sub(name);
    Surface f;
    f.name = name;
    f.normal_B = s.vec3("normal");
    if (!(f.normal_B.norm() > 0.0)) s.fail("normal", "must not be zero");
    f.area_m2 = s.positive("area_m2");
    f.position_G = s.vec3("position_m");
    f.rho_s = s.inRange("rho_s", 0.0, 1.0);
    f.rho_d = s.inRange("rho_d", 0.0, 1.0);
    sc.surfaces.push_back(f);
  }
  try {
    return finalizeSpacecraft(sc);
  } catch (const std::invalid_argument& e) {
    r.fail("inertia_kgm2", e.what());
  }
}

}  // namespace adcs
