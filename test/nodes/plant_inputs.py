"""The truth's sim/state as the plant's sensor nodes receive it, for their node-level tests."""
import math

from cubesat_adcs.msg import TruthState

import adcs_names as names
import node_harness as nh

R_N_M = [7.0e6, 0.0, 0.0]       # a position outside the Earth, ECI [m]
V_N_M_S = [0.0, 7.5e3, 0.0]     # ECI [m/s]
B_N_T = [2.0e-5, -1.0e-5, 3.0e-5]


def truth_state(clock, k, A_BN, omega_B, sun_N, blackout=False):
    m = TruthState()
    m.header.stamp = clock.stamp(k)
    m.header.frame_id = names.frame.ECI
    m.tick = k
    m.A_BN = list(A_BN)
    nh.set_xyz(m.omega_BN_B, omega_B)
    m.h_rw = [0.0] * nh.unit_counts()[1]
    m.propellant_used = 0.0
    nh.set_xyz(m.r_N, R_N_M)
    nh.set_xyz(m.v_N, V_N_M_S)
    m.true_anomaly = 0.5
    nh.set_xyz(m.sun_dir_N, nh.unit(sun_N))
    m.lit_fraction = 1.0
    nh.set_xyz(m.b_N, B_N_T)
    m.gmst = 1.0
    m.star_tracker_blackout = blackout
    return m


def malformed_states(clock, k, good):
    """Bad versions of the good state of tick k: a NaN rate, a tick field that disagrees with
    the stamp, a stamp off the tick grid, the stamp of the tick before (stale) and one far
    ahead."""
    nan, wrong_tick, off_grid, stale, future = (
        truth_state(clock, k, good.A_BN, nh.xyz(good.omega_BN_B), nh.xyz(good.sun_dir_N))
        for _ in range(5))
    nan.omega_BN_B.y = math.nan
    wrong_tick.tick = k + 1
    off_grid.header.stamp = clock.stamp(k, clock.dt_ns // 2)
    stale.header.stamp, stale.tick = clock.stamp(k - 1), k - 1
    future.header.stamp, future.tick = clock.stamp(k + nh.FAR_AHEAD_TICKS), k + nh.FAR_AHEAD_TICKS
    return [(names.topic.TRUTH_STATE, m) for m in (nan, wrong_tick, off_grid, stale, future)]
