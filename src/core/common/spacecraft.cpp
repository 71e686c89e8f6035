#include "cubesat_adcs/core/common/spacecraft.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/param_table.h"

namespace adcs {

namespace {

// Largest asymmetry |I_ij - I_ji| accepted as round-off, relative to max |I_ij|.
constexpr double kInertiaSymmetryRelativeTolerance = 1e-12;

}  // namespace

const ParamTable<Spacecraft>& spacecraftParamTable() {
  using S = Spacecraft;
  static const ParamTable<S> table{
      "Spacecraft",
      {{"mass_kg", "mass_kg", &S::mass_kg, units::si("kg"), Bounds::positive(), "total mass"},
       {"drag_coefficient", "drag_coefficient", &S::drag_coefficient, units::si("-"),
        Bounds::positive(), "C_D of every surface"},
       {"dipole_noise_sigma_am2", "dipole_noise_sigma_Am2", &S::dipole_noise_sigma_Am2,
        units::si("A m^2"), Bounds::nonNegative(), "Gauss-Markov dipole noise, per axis"},
       {"dipole_noise_tau_s", "dipole_noise_tau_s", &S::dipole_noise_tau_s, units::si("s"),
        Bounds::positive(), "its correlation time"}},
      {{"dimensions_m", "dimensions_m", &S::dimensions_m, units::si("m"), Bounds::positive(),
        "bus edges [Lx, Ly, Lz]"},
       {"com_m", "com_G", &S::com_G, units::si("m"), Bounds::any(),
        "centre of mass from the geometric centre"},
       {"residual_dipole_am2", "residual_dipole_B", &S::residual_dipole_B, units::si("A m^2"),
        Bounds::any(), "mean residual dipole, BODY"}}};
  return table;
}

const ParamTable<Surface>& surfaceParamTable() {
  using S = Surface;
  static const ParamTable<S> table{
      "Surface",
      {{"area_m2", "area_m2", &S::area_m2, units::si("m^2"), Bounds::positive(), "area"},
       {"rho_s", "rho_s", &S::rho_s, units::si("-"), Bounds::closed(0.0, 1.0),
        "specular reflection coefficient"},
       {"rho_d", "rho_d", &S::rho_d, units::si("-"), Bounds::closed(0.0, 1.0),
        "diffuse reflection coefficient"}},
      {{"normal", "normal_B", &S::normal_B, units::si("-"), Bounds::any(),
        "outward normal, BODY (not zero; normalized)"},
       {"position_m", "position_G", &S::position_G, units::si("m"), Bounds::any(),
        "centre of pressure from the geometric centre"}}};
  return table;
}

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
  validateFields(spacecraftParamTable(), sc);
  const Vec3 J = principalMoments(sc.inertia_B, "spacecraft inertia");
  // Triangle inequality of principal moments: a physical mass distribution.
  if (J(0) + J(1) < J(2) * (1.0 - 1e-12)) {
    throw std::invalid_argument("spacecraft inertia violates the triangle inequality");
  }
  sc.inertia_inv_B = sc.inertia_B.inverse();
  for (Surface& s : sc.surfaces) {
    try {
      validateFields(surfaceParamTable(), s);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("surface " + s.name + ": " + e.what());
    }
    if (!(s.normal_B.norm() > 0.0)) {
      throw std::invalid_argument("surface " + s.name + ": zero normal");
    }
    if (s.rho_s + s.rho_d > 1.0) {
      throw std::invalid_argument("surface " + s.name + ": need rho_s + rho_d <= 1");
    }
    s.normal_B.normalize();
    s.lever_B = s.position_G - sc.com_G;
  }
  return sc;
}

Spacecraft loadSpacecraft(const ParamReader& r) {
  Spacecraft sc;
  loadFields(r, spacecraftParamTable(), sc);
  sc.inertia_B = r.mat3("inertia_kgm2");
  const ParamReader surfaces = r.sub("surfaces");
  for (const std::string& name : r.children("surfaces")) {
    const ParamReader s = surfaces.sub(name);
    Surface f;
    f.name = name;
    loadFields(s, surfaceParamTable(), f);
    if (!(f.normal_B.norm() > 0.0)) s.fail("normal", "must not be zero");
    sc.surfaces.push_back(f);
  }
  try {
    return finalizeSpacecraft(sc);
  } catch (const std::invalid_argument& e) {
    r.fail("inertia_kgm2", e.what());
  }
}

}  // namespace adcs
