// Elementary rotations and DCM helpers. Convention (docs/model.md "Frames"): a DCM A_XY maps
// components in frame Y to components in frame X; R1, R2, R3 are the report's frame
// rotations with R1's sign typo fixed: R1(a) = [[1,0,0],[0,c,s],[0,-s,c]].
#pragma once

#include <Eigen/Geometry>

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

Mat3 R1(double a_rad);
Mat3 R2(double a_rad);
Mat3 R3(double a_rad);

/// Cross-product matrix: skew(a) * b == a.cross(b).
Mat3 skew(const Vec3& a);

/// Nearest proper rotation matrix (polar decomposition through the SVD).
Mat3 orthonormalize(const Mat3& A);

/// Rotation angle of a DCM in [0, pi] [rad], the one definition every angle of the code uses:
/// acos((tr A - 1) / 2), computed as atan2(|alpha|, (tr A - 1) / 2) with alpha the vector of
/// A's skew part, the same value for a rotation matrix but accurate near 0 and pi, where acos
/// loses half the digits.
double rotationAngle(const Mat3& A);

/// Rotation angle between two attitudes, the angle of A_a A_b^T [rad].
double errorAngle(const Mat3& A_a, const Mat3& A_b);

/// Exact DCM propagation over dt for a constant body rate: A(t+dt) = exp(-[w x] dt) A(t).
Mat3 propagateDcm(const Mat3& A_BN, const Vec3& omega_BN_B, double dt_s);

/// True when A is orthonormal with det +1 to `tol`.
bool isRotation(const Mat3& A, double tol = 1e-9);

/// ROS edge only: the Hamilton quaternion (x, y, z, w) of the rotation that takes frame N's
/// axes onto frame B's, i.e. the orientation of B in N, whose rotation matrix is A_BN^T.
Eigen::Quaterniond orientationQuaternion(const Mat3& A_BN);

/// Inverse of orientationQuaternion: the DCM A_BN of an orientation of B in N.
Mat3 dcmFromOrientation(const Eigen::Quaterniond& q_NB);

}  // namespace adcs
