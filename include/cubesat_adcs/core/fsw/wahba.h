// Wahba's problem by SVD (report eqs. 32-33 as fixed by docs/model.md
// "Attitude determination"): the DCM A_BN minimising sum_i w_i |s_i - A v_i|^2.
#pragma once

#include <vector>

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Attitude profile matrix B = sum_i w_i s_i v_i^T. Inputs are normalised here. Throws
/// std::invalid_argument on size mismatch, fewer than 2 pairs, non-finite or zero vectors,
/// non-positive or non-finite weights.
Mat3 attitudeProfileMatrix(const std::vector<Vec3>& s_B, const std::vector<Vec3>& v_N,
                           const std::vector<double>& weights);

/// The proper rotation maximising tr(A^T B): B = U S V^T, A = U diag(1, 1, det U det V) V^T.
/// Throws std::invalid_argument when B is not finite or has rank below 2.
Mat3 attitudeFromProfileMatrix(const Mat3& B);

/// Optimal A_BN from measured body directions s_B and reference directions v_N. Throws
/// std::invalid_argument (see attitudeProfileMatrix) and on degenerate geometry: fewer than
/// two non-parallel directions in s_B or in v_N.
Mat3 solveWahba(const std::vector<Vec3>& s_B, const std::vector<Vec3>& v_N,
                const std::vector<double>& weights);

}  // namespace adcs
