// Mission reference frames (docs/model.md "Frames"): ECEF, LVLH and SUN as DCMs from ECI.
#pragma once

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// A_EN: ECI -> ECEF, R3(GMST).
Mat3 A_EN(double gmst_rad);

/// A_LN: ECI -> LVLH. x along-track (h x r normalised), y orbit normal h/|h|, z radial
/// outward r/|r|. Throws std::invalid_argument for a degenerate (r parallel to v) state.
Mat3 A_LN(const Vec3& r_N, const Vec3& v_N);

/// Angular velocity of LVLH w.r.t. ECI in LVLH axes: [0, +|h|/r^2, 0] [rad/s].
Vec3 omega_LN_L(const Vec3& r_N, const Vec3& v_N);

/// A_SN: ECI -> SUN. z the Sun direction, x = normalize(h_hat x s_hat), y = z x x.
/// Throws std::invalid_argument when the Sun lies along the orbit normal.
Mat3 A_SN(const Vec3& sun_dir_N, const Vec3& orbit_normal_N);

/// Rows of a DCM as axes: the axis i of frame X in ECI is A_XN.row(i).
inline Vec3 axisOf(const Mat3& A_XN, int i) { return A_XN.row(i).transpose(); }

}  // namespace adcs
