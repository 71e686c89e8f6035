// Rigid spacecraft model (report section 4, table 3; docs/model.md "Spacecraft").
#pragma once

#include <string>
#include <vector>

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

struct Surface {
  std::string name;
  Vec3 normal_B = Vec3::Zero();  ///< outward unit normal, BODY
  double area_m2 = 0.0;
  Vec3 position_G = Vec3::Zero();  ///< centre of pressure from the geometric centre [m]
  Vec3 lever_B = Vec3::Zero();     ///< r_i = position - CoM, BODY [m]
  double rho_s = 0.0;              ///< specular reflection coefficient
  double rho_d = 0.0;              ///< diffuse reflection coefficient
};

struct Spacecraft {
  double mass_kg = 0.0;
  Vec3 dimensions_m = Vec3::Zero();  ///< L = [Lx, Ly, Lz] of the bus
  Mat3 inertia_B = Mat3::Zero();     ///< about the CoM, BODY [kg m^2]
  Mat3 inertia_inv_B = Mat3::Zero();
  Vec3 com_G = Vec3::Zero();  ///< centre of mass from the geometric centre [m]
  std::vector<Surface> surfaces;
  double drag_coefficient = 0.0;
  Vec3 residual_dipole_B = Vec3::Zero();  ///< mean residual dipole [A m^2]
  double dipole_noise_sigma_Am2 = 0.0;    ///< Gauss-Markov on-board activity, per axis
  double dipole_noise_tau_s = 0.0;        ///< its correlation time
};

/// The numeric keys of "spacecraft/..." (mass, drag, dipole, bus size, CoM) and of each
/// "spacecraft/surfaces/<name>/..."; finalizeSpacecraft checks every member against them.
const ParamTable<Spacecraft>& spacecraftParamTable();
const ParamTable<Surface>& surfaceParamTable();

/// Principal moments of inertia, ascending [kg m^2]. Throws std::invalid_argument
/// "<name> must be finite|symmetric|positive definite" when inertia_B is not a finite,
/// symmetric (to 1e-12 relative) positive definite matrix.
Vec3 principalMoments(const Mat3& inertia_B, const std::string& name);

/// Validate and complete (inverse inertia, lever arms, unit normals). Throws
/// std::invalid_argument naming the field: a member outside spacecraftParamTable() or
/// surfaceParamTable() ("Spacecraft.mass_kg: must be positive, got 0"), non-symmetric or
/// non-positive-definite inertia, zero-normal surfaces, rho_s + rho_d above 1.
Spacecraft finalizeSpacecraft(Spacecraft sc);

/// Load "spacecraft/..." (config/spacecraft.yaml) and finalize; errors name the key.
Spacecraft loadSpacecraft(const ParamReader& spacecraft);

}  // namespace adcs
