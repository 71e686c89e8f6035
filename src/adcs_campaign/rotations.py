"""Rotation helpers for the dispersions (numpy only, no scipy version dependence).

A rotation vector phi (axis * angle, radians) maps to the matrix exp([phi x]) by Rodrigues'
formula. `uniform_rotation` draws a Haar-uniform rotation from four normals (a uniformly
distributed unit quaternion); `small_rotation` draws phi ~ N(0, sigma^2) per axis.
"""

import math

import numpy as np


def skew(v):
    """[v x], the cross-product matrix of a 3-vector."""
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def from_rotvec(phi):
    """exp([phi x]) for a rotation vector phi [rad] (Rodrigues)."""
    phi = np.asarray(phi, dtype=float)
    angle = float(np.linalg.norm(phi))
    if angle < 1e-12:
        return np.eye(3) + skew(phi)
    k = skew(phi / angle)
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def to_rotvec(R):
    """The rotation vector [rad] of a rotation matrix (inverse of from_rotvec, angle <= pi)."""
    R = np.asarray(R, dtype=float)
    c = max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))
    angle = math.acos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        return w / 2.0
    if math.pi - angle < 1e-6:  # near pi: axis from the symmetric part
        B = (R + np.eye(3)) / 2.0
        axis = np.sqrt(np.clip(np.diag(B), 0.0, None))
        i = int(np.argmax(axis))
        axis = B[i] / math.sqrt(B[i, i])
        return axis * angle
    return w * (angle / (2.0 * math.sin(angle)))


def from_quaternion(q):
    """Rotation matrix of a unit quaternion q = [x, y, z, w] (scalar last)."""
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def uniform_rotation(rng):
    """A Haar-uniform random rotation matrix."""
    q = rng.standard_normal(4)
    while np.linalg.norm(q) < 1e-12:
        q = rng.standard_normal(4)
    return from_quaternion(q)


def orthonormalize(R):
    """The nearest rotation matrix (SVD), to keep products of rotations at round-off level."""
    u, _, vt = np.linalg.svd(R)
    M = u @ vt
    if np.linalg.det(M) < 0:
        u[:, -1] = -u[:, -1]
        M = u @ vt
    return M


def is_rotation(R, tol=1e-9):
    R = np.asarray(R, dtype=float).reshape(3, 3)
    return bool(np.abs(R @ R.T - np.eye(3)).max() <= tol and abs(np.linalg.det(R) - 1.0) <= tol)
