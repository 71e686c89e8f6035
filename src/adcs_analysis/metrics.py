"""Pure functions on numpy arrays: no bag, no files, no plotting.

Conventions: t in sim seconds, k = tick index (t = k dt), DCMs as (n, 3, 3) arrays, angles
returned in radians unless the name ends in _deg.
"""

import numpy as np

import adcs_names as names
from cubesat_adcs.msg import AttitudeEstimate, TorqueCommand

# The modes are the registry's (names.yaml modes and mode_sets, which msg/ModeStatus.msg and the
# C++ adcs::Mode / isPointingMode agree with): names.mode.SLEW, names.MODES, names.POINTING_MODES
# (with an attitude target, TorqueCommand.target != 0). The message constants are the
# generated messages'.
ACTUATORS_WHEELS_AND_JETS = TorqueCommand.ACTUATORS_WHEELS_AND_JETS
SOURCE_GYRO_PROPAGATION = AttitudeEstimate.SOURCE_GYRO_PROPAGATION


def mode_name(mode):
    """Name of a ModeStatus.MODE_* number ("UNKNOWN" for anything else)."""
    m = int(mode)
    return names.MODES[m] if 0 <= m < len(names.MODES) else 'UNKNOWN'


def rotation_angle(R):
    """Rotation angle [rad] of DCMs R (..., 3, 3), in [0, pi].

    atan2(|axial vector of R - R^T| / 2, (tr R - 1) / 2): accurate for small angles too,
    unlike acos((tr R - 1) / 2). The Python side's one implementation, for scripts/viz_markers
    (the analysis takes its error angles from adcs_bag_metrics); test_metrics compares it with
    adcs_sim's est_error_deg, the C++ error angle.
    """
    R = np.asarray(R, dtype=float)
    c = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                  R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    s = 0.5 * np.linalg.norm(v, axis=-1)
    return np.arctan2(s, c)


def relative_angle(A, B):
    """Rotation angle [rad] of A B^T for DCMs A, B (..., 3, 3): the angle between them."""
    return rotation_angle(np.einsum('...ij,...kj->...ik', np.asarray(A, dtype=float),
                                    np.asarray(B, dtype=float)))


def omega_dot_norm(torque_B, inertia):
    """|I^-1 T| [rad/s^2] per row of torque_B (n, 3) [N m], inertia (3, 3) [kg m^2]."""
    return np.linalg.norm(np.linalg.solve(inertia, np.asarray(torque_B, dtype=float).T), axis=0)


def join(k_a, k_b):
    """Ticks present in both sorted tick arrays: (k, index into a, index into b)."""
    return np.intersect1d(k_a, k_b, assume_unique=True, return_indices=True)


def step_lookup(k_query, k_src, values, fill=-1):
    """Zero-order hold: values at the latest k_src <= k_query (fill before the first)."""
    values = np.asarray(values, dtype=float)
    idx = np.searchsorted(np.asarray(k_src), np.asarray(k_query), side='right') - 1
    if not len(values):
        return np.full(np.shape(idx), fill, dtype=float)
    return np.where(idx >= 0, values[np.clip(idx, 0, None)], fill)


def first_index(mask):
    """Index of the first True of a boolean array, or None."""
    idx = np.flatnonzero(mask)
    return int(idx[0]) if len(idx) else None


def stats(values):
    """mean, p95 (95th percentile), max and n of the finite values; None entries if empty."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if not len(v):
        return {'mean': None, 'p95': None, 'max': None, 'n': 0}
    return {'mean': float(np.mean(v)), 'p95': float(np.percentile(v, 95)),
            'max': float(np.max(v)), 'n': int(len(v))}


def availability(t, flag, t_start=-np.inf):
    """Fraction of samples with flag true among those with t >= t_start (None if none)."""
    sel = np.asarray(t) >= t_start
    if not np.any(sel):
        return None
    return float(np.mean(np.asarray(flag)[sel] != 0))


def tick_coverage(k, t_end_s, dt_s):
    """Ticks in the bag vs expected (t_end / dt + 1, ticks 0..k_end), and the gaps.

    Returns dict: ticks_in_bag, ticks_expected, ticks_missing, gaps (list of [t_from, t_to] of
    each run of missing ticks, in s; a run at the start counts from t = 0).
    """
    k = np.unique(np.asarray(k, dtype=np.int64))
    k_end = int(round(t_end_s / dt_s))
    k = k[(k >= 0) & (k <= k_end)]
    expected = k_end + 1
    bounds = np.concatenate([[-1], k, [k_end + 1]])
    gaps = [[round(float((a + 1) * dt_s), 6), round(float((b - 1) * dt_s), 6)]
            for a, b in zip(bounds[:-1], bounds[1:]) if b - a > 1]
    return {'ticks_in_bag': int(len(k)), 'ticks_expected': int(expected),
            'ticks_missing': int(expected - len(k)), 'gaps': gaps}


def intervals(t, flag, dt_s, max_gap_s=None):
    """Runs of consecutive samples with flag true as [(t_start, t_last + dt)], for shading.

    Missing samples between two flagged ones are bridged, unless the time gap exceeds
    max_gap_s (then the run ends at the sample before the gap).
    """
    t = np.asarray(t, dtype=float)
    flag = np.asarray(flag) != 0
    if not len(t):
        return []
    # run boundaries: flag changes, or a gap too long to bridge inside a flagged run
    breaks = np.flatnonzero(flag[1:] != flag[:-1]) + 1
    if max_gap_s is not None:
        long_gap = np.flatnonzero((np.diff(t) > max_gap_s) & flag[1:] & flag[:-1]) + 1
        breaks = np.union1d(breaks, long_gap)
    starts = np.concatenate([[0], breaks])
    ends = np.concatenate([breaks, [len(t)]])
    return [(float(t[a]), float(t[b - 1] + dt_s)) for a, b in zip(starts, ends) if flag[a]]


def actuator_config(modes, actuators):
    """"wheels_and_jets" if any command in a pointing mode uses the wheels, else "jets"."""
    modes = np.asarray(modes)
    pointing = np.isin(modes, names.POINTING_MODES)
    if np.any(np.asarray(actuators)[pointing] == ACTUATORS_WHEELS_AND_JETS):
        return 'wheels_and_jets'
    return 'jets'


def lockstep_stats(sim_t, late, rejected, rtf):
    """Lockstep counters from the truth node's cumulative diagnostics.

    late/rejected are running counts (the last sample is the total); rtf is the cumulative
    real-time factor sim time / wall time since the start, so its last sample is the mean of
    the run. Also returns the per-interval real-time factor (sim dt / wall dt between
    samples) as 'rtf_interval' with its times 'rtf_interval_t'.
    """
    sim_t = np.asarray(sim_t, dtype=float)
    rtf = np.asarray(rtf, dtype=float)
    ok = np.isfinite(sim_t) & np.isfinite(rtf) & (rtf > 0)
    wall = np.full_like(sim_t, np.nan)
    wall[ok] = sim_t[ok] / rtf[ok]
    st, wl = sim_t[ok], wall[ok]
    d_sim, d_wall = np.diff(st), np.diff(wl)
    good = d_wall > 0
    interval = d_sim[good] / d_wall[good]
    finite = lambda a: a[np.isfinite(a)]  # noqa: E731
    late_f, rej_f = finite(np.asarray(late, float)), finite(np.asarray(rejected, float))
    return {
        'late_commands': int(late_f[-1]) if len(late_f) else None,
        'rejected_commands': int(rej_f[-1]) if len(rej_f) else None,
        'real_time_factor_mean': float(rtf[ok][-1]) if np.any(ok) else None,
        'real_time_factor_min_interval': float(np.min(interval)) if len(interval) else None,
        'wall_time_s': float(wl[-1]) if len(wl) else None,
        'rtf_interval_t': st[1:][good],
        'rtf_interval': interval,
    }
