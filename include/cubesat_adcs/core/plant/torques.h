// Perturbation torques (report section 7, docs/model.md "Perturbation torques"), each
// available separately for logging and for the report's figures 2-3.
#pragma once

#include <string>

#include "cubesat_adcs/core/common/spacecraft.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Which disturbance torques act on the truth dynamics.
struct TorqueSet {
  bool gravity_gradient = true;
  bool drag = true;
  bool magnetic = true;
  bool srp = true;
  static TorqueSet all() { return {}; }
  static TorqueSet none() { return {false, false, false, false}; }
  /// "all", "none", or a comma list of gg, ad, mf, srp. Throws std::invalid_argument naming
  /// the bad item.
  static TorqueSet parse(const std::string& text);
  std::string toString() const;
};

struct DisturbanceTorques {
  Vec3 gg_B = Vec3::Zero();   ///< gravity gradient [N m]
  Vec3 ad_B = Vec3::Zero();   ///< aerodynamic drag [N m]
  Vec3 mf_B = Vec3::Zero();   ///< residual dipole in the geomagnetic field [N m]
  Vec3 srp_B = Vec3::Zero();  ///< solar radiation pressure [N m]
  Vec3 total_B() const { return gg_B + ad_B + mf_B + srp_B; }
};

/// Gravity gradient, 3 mu / r^3 c x (I c) with c = r_hat in BODY (eq. 21 for diagonal I).
Vec3 gravityGradientTorque(double mu_m3_s2, const Vec3& r_B_m, const Mat3& inertia_B);

/// Drag: sum_i r_i x F_i, F_i = -1/2 rho cd |v_r|^2 A_i (n_i . v_hat) v_hat for exposed faces;
/// v_rel_B is the spacecraft velocity relative to the air in BODY [m/s].
Vec3 dragTorque(const Spacecraft& sc, double density_kg_m3, const Vec3& v_rel_B);

/// Magnetic: m x b (eq. 28), dipole [A m^2] and field [T] in BODY.
Vec3 magneticTorque(const Vec3& dipole_B, const Vec3& b_B_T);

/// SRP (eq. 31): pressure [N/m^2] already scaled by distance and lit fraction; sun_dir_B
/// the unit vector to the Sun in BODY.
Vec3 srpTorque(const Spacecraft& sc, double pressure_N_m2, const Vec3& sun_dir_B);

}  // namespace adcs
