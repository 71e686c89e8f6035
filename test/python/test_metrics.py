"""Unit tests of src/adcs_analysis/metrics.py (and the pure parts of bagio and config).

Run: /usr/bin/python3 -m unittest discover -s test/python   or   nosetests3 test/python
Every expected value is a closed form or a hand computation, stated next to it.
"""

import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import adcs_names as names  # noqa: E402
from adcs_analysis import analysis  # noqa: E402

from adcs_analysis import bagio  # noqa: E402
from adcs_analysis import config  # noqa: E402
from adcs_analysis import figures  # noqa: E402
from adcs_analysis import metrics as mx  # noqa: E402


def rot_x(a):
    """R1(a) of docs/model.md "Orbit" (frame rotation about x by a)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


class RotationAngleTest(unittest.TestCase):
    def test_angle_of_elementary_rotations(self):
        # The rotation angle of R1(a) or R3(a) is |a| for a in [0, pi] (definition).
        for a in (0.0, 1e-7, 1e-3, 0.3, 2.0, math.pi - 1e-4):
            self.assertAlmostEqual(float(mx.rotation_angle(rot_x(a))), a, delta=1e-12)
            self.assertAlmostEqual(float(mx.rotation_angle(rot_z(-a))), a, delta=1e-12)

    def test_small_angle_is_accurate(self):
        # acos((tr - 1) / 2) would give 0 or ~2e-8 here; atan2 keeps 1e-9 rad to 1e-6 relative.
        self.assertAlmostEqual(float(mx.rotation_angle(rot_x(1e-9))) / 1e-9, 1.0, delta=1e-6)

    def test_stack_and_relative_angle(self):
        # R3(0.4) R3(0.1)^T = R3(0.3): angle 0.3; R1(a) R1(a)^T = I: angle 0.
        A = np.stack([rot_z(0.4), rot_x(0.7)])
        B = np.stack([rot_z(0.1), rot_x(0.7)])
        np.testing.assert_allclose(mx.relative_angle(A, B), [0.3, 0.0], atol=1e-12)

    def test_composed_rotation(self):
        # Two quarter turns about orthogonal axes compose to a 120 deg rotation
        # (quaternion product: cos(theta/2) = cos^2(pi/4) = 1/2).
        R = rot_x(math.pi / 2) @ rot_z(math.pi / 2)
        self.assertAlmostEqual(float(mx.rotation_angle(R)), 2 * math.pi / 3, delta=1e-12)


class RotationAngleAgainstCppTest(unittest.TestCase):
    def test_estimation_error_is_adcs_sims(self):
        # adcs_sim --out writes each tick's true A_BN (a11..a33), the estimate's (est_a11..)
        # and est_error_deg, the C++ rotationAngle of A_est A_true^T (printed with 7 digits):
        # relative_angle must give the same angles. 100 s of detumbling, a row a second.
        tool = analysis.find_bag_metrics()
        self.assertIsNotNone(tool, 'adcs_bag_metrics is not built (make build)')
        tmp = tempfile.mkdtemp(prefix='test_metrics_')
        self.addCleanup(shutil.rmtree, tmp)
        path = os.path.join(tmp, 'run.csv')
        proc = subprocess.run([os.path.join(os.path.dirname(tool), 'adcs_sim'), '--quiet',
                               '--duration', '100', '--out', path, '--out-every', '1'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        self.assertEqual(proc.returncode, 0, proc.stdout.decode('utf-8', 'replace'))
        with open(path) as f:
            rows = [r for r in csv.DictReader(f) if r['est_valid'] == '1']
        self.assertGreaterEqual(len(rows), 100)
        cells = ['a%d%d' % (i, j) for i in (1, 2, 3) for j in (1, 2, 3)]
        A = np.array([[float(r[c]) for c in cells] for r in rows]).reshape(-1, 3, 3)
        E = np.array([[float(r['est_' + c]) for c in cells] for r in rows]).reshape(-1, 3, 3)
        cpp_deg = np.array([float(r['est_error_deg']) for r in rows])
        self.assertGreater(np.min(cpp_deg), 1e-5)  # angles the comparison can resolve
        # 7 printed digits of est_error_deg; the DCMs' 12 decimals move a 1e-4 rad angle by
        # < 1e-8 relative
        np.testing.assert_allclose(np.degrees(mx.relative_angle(E, A)), cpp_deg, rtol=2e-6)
        # one pair (scripts/viz_markers) is the stack's element
        self.assertEqual(float(mx.relative_angle(E[0], A[0])),
                         float(mx.relative_angle(E[:1], A[:1])[0]))


class RegistryModesTest(unittest.TestCase):
    def test_modes_and_constants_are_the_registrys_and_the_messages(self):
        # names.yaml mode_sets (which C++ isPointingMode is static_asserted against) and the
        # generated messages' constants (msg/TorqueCommand.msg, AttitudeEstimate.msg).
        from cubesat_adcs.msg import AttitudeEstimate, ModeStatus, TorqueCommand
        self.assertEqual(names.POINTING_MODES, (ModeStatus.MODE_SLEW, ModeStatus.MODE_SUN_POINTING,
                                                ModeStatus.MODE_EARTH_POINTING,
                                                ModeStatus.MODE_DESATURATION))
        self.assertEqual(names.DETUMBLING_MODES, (ModeStatus.MODE_DETUMBLE_COARSE,
                                                  ModeStatus.MODE_DETUMBLE_FINE))
        self.assertEqual(mx.ACTUATORS_WHEELS_AND_JETS, TorqueCommand.ACTUATORS_WHEELS_AND_JETS)
        self.assertEqual(mx.SOURCE_GYRO_PROPAGATION, AttitudeEstimate.SOURCE_GYRO_PROPAGATION)


class OmegaDotTest(unittest.TestCase):
    def test_inertia_inverse(self):
        # I = diag(1/30, 1/15, 13/150) (docs/model.md "Spacecraft"): I^-1 = diag(30, 15, 150/13).
        inertia = np.diag([1 / 30, 1 / 15, 13 / 150])
        T = np.array([[1e-6, 0, 0], [0, 1e-6, 1e-6], [0, 0, 0]])
        expected = [30e-6, math.hypot(15e-6, 150e-6 / 13), 0.0]
        np.testing.assert_allclose(mx.omega_dot_norm(T, inertia), expected, rtol=1e-12)


class StatsTest(unittest.TestCase):
    def test_stats_of_1_to_20(self):
        # mean 10.5; numpy's linear p95 at position 0.95 * 19 = 18.05 -> 19 + 0.05 = 19.05.
        s = mx.stats(np.arange(1, 21))
        self.assertAlmostEqual(s['mean'], 10.5)
        self.assertAlmostEqual(s['p95'], 19.05)
        self.assertEqual(s['max'], 20.0)
        self.assertEqual(s['n'], 20)

    def test_non_finite_ignored_and_empty(self):
        s = mx.stats([1.0, float('nan'), 3.0, float('inf')])
        self.assertEqual((s['mean'], s['max'], s['n']), (2.0, 3.0, 2))
        self.assertEqual(mx.stats([]), {'mean': None, 'p95': None, 'max': None, 'n': 0})

    def test_legend_text_of_stats(self):
        # The comparison figure's legend: a run that never finished the slew has no values.
        self.assertEqual(figures._mean_p95(mx.stats([])), 'n/a')
        self.assertEqual(figures._mean_p95(None), 'n/a')
        self.assertEqual(figures._mean_p95(mx.stats(np.arange(1, 21))),
                         'mean 10.5 deg, p95 19.1 deg')
        self.assertEqual(figures._mean_p95(mx.stats([0.0])), 'mean 0 deg, p95 0 deg')

    def test_mode_names(self):
        # Each ModeStatus.msg constant MODE_<name> = n (the generated message, not the
        # registry the analysis reads) is mode n's name.
        from cubesat_adcs.msg import ModeStatus
        constants = [a for a in dir(ModeStatus) if a.startswith('MODE_')]
        self.assertEqual(len(constants), len(names.MODES))
        for attr in constants:
            self.assertEqual(mx.mode_name(getattr(ModeStatus, attr)), attr[len('MODE_'):])
        self.assertEqual(mx.mode_name(len(constants) + 2), 'UNKNOWN')


class TimelineTest(unittest.TestCase):
    def test_step_lookup(self):
        # zero-order hold of modes set at ticks 0, 10, 20; fill before the first
        out = mx.step_lookup([-1, 0, 5, 10, 19, 25], [0, 10, 20], [0, 1, 2])
        np.testing.assert_array_equal(out, [-1, 0, 0, 1, 1, 2])
        np.testing.assert_array_equal(mx.step_lookup([3], [], []), [-1])

    def test_join(self):
        k, ia, ib = mx.join(np.array([1, 2, 3, 5]), np.array([2, 3, 4, 5]))
        np.testing.assert_array_equal(k, [2, 3, 5])
        np.testing.assert_array_equal(ia, [1, 2, 3])
        np.testing.assert_array_equal(ib, [0, 1, 3])

    def test_tick_coverage(self):
        # t_end = 2 s at dt = 0.1: 21 ticks expected; ticks 0-2 and 10-11 missing.
        k = np.array([3, 4, 5, 6, 7, 8, 9, 12, 13, 14, 15, 16, 17, 18, 19, 20])
        cov = mx.tick_coverage(k, 2.0, 0.1)
        self.assertEqual(cov['ticks_expected'], 21)
        self.assertEqual(cov['ticks_in_bag'], 16)
        self.assertEqual(cov['ticks_missing'], 5)
        np.testing.assert_allclose(cov['gaps'], [[0.0, 0.2], [1.0, 1.1]])

    def test_tick_coverage_complete(self):
        cov = mx.tick_coverage(np.arange(11), 1.0, 0.1)
        self.assertEqual((cov['ticks_missing'], cov['gaps']), (0, []))

    def test_intervals(self):
        # runs of True; the missing samples 0.4, 0.5 inside a run are bridged unless
        # max_gap_s is shorter than the gap.
        t = [0.0, 0.1, 0.2, 0.3, 0.6, 0.7, 0.8]
        f = [1, 1, 0, 1, 1, 0, 1]
        self.assertEqual(mx.intervals(t, f, 0.1), [(0.0, 0.2), (0.3, 0.7), (0.8, 0.9)])
        np.testing.assert_allclose(mx.intervals(t, f, 0.1, max_gap_s=0.15),
                                   [(0.0, 0.2), (0.3, 0.4), (0.6, 0.7), (0.8, 0.9)])
        self.assertEqual(mx.intervals([], [], 0.1), [])
        self.assertEqual(mx.intervals([0.0, 0.1], [0, 0], 0.1), [])


class AvailabilityTest(unittest.TestCase):
    def test_after_start(self):
        # from t = 2 on: samples 2..9 (8), of which 4 and 5 invalid -> 6 / 8
        t = np.arange(10.0)
        valid = np.ones(10)
        valid[[0, 1, 4, 5]] = 0
        self.assertAlmostEqual(mx.availability(t, valid, 2.0), 0.75)
        self.assertAlmostEqual(mx.availability(t, valid), 0.6)
        self.assertIsNone(mx.availability(t, valid, 20.0))


class ActuatorConfigTest(unittest.TestCase):
    def test_config_rule(self):
        # Detumbling (modes 0, 1) always uses jets (actuators 0); a pointing command (2..5)
        # with ACTUATORS_WHEELS_AND_JETS = 1 makes the run "wheels_and_jets".
        self.assertEqual(mx.actuator_config([0, 1, 2, 3], [0, 0, 1, 1]), 'wheels_and_jets')
        self.assertEqual(mx.actuator_config([0, 1, 2, 3], [0, 0, 0, 0]), 'jets')
        self.assertEqual(mx.actuator_config([0, 1, 6], [1, 1, 1]), 'jets')
        self.assertEqual(mx.actuator_config([5], [1]), 'wheels_and_jets')


class LockstepTest(unittest.TestCase):
    def test_counters_and_rtf(self):
        # rtf = sim / wall since the start. Wall times 1, 2, 4 s at sim 10, 20, 30 s:
        # rtf 10, 10, 7.5; per interval 10 / 1 = 10 and 10 / 2 = 5; counters are cumulative.
        ls = mx.lockstep_stats([10, 20, 30], [0, 1, 3], [0, 0, 1], [10, 10, 7.5])
        self.assertEqual(ls['late_commands'], 3)
        self.assertEqual(ls['rejected_commands'], 1)
        self.assertAlmostEqual(ls['real_time_factor_mean'], 7.5)
        self.assertAlmostEqual(ls['wall_time_s'], 4.0)
        np.testing.assert_allclose(ls['rtf_interval'], [10.0, 5.0])
        self.assertAlmostEqual(ls['real_time_factor_min_interval'], 5.0)

    def test_empty(self):
        ls = mx.lockstep_stats([], [], [], [])
        self.assertIsNone(ls['late_commands'])
        self.assertIsNone(ls['real_time_factor_mean'])


class BuildTableTest(unittest.TestCase):
    def test_sorted_deduplicated(self):
        # rows out of order with tick 1 twice: one row per tick, the last one of tick 1 kept.
        rows = [(0.2, 0.0, 0.0, 0.0), (0.1, 1.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0),
                (0.1, 0.0, 0.0, 0.0)]
        tb = bagio.build_table('star_tracker', rows, 0.1)
        np.testing.assert_array_equal(tb.k, [0, 1, 2])
        np.testing.assert_array_equal(tb.valid, [0.0, 0.0, 0.0])
        self.assertEqual(len(tb), 3)
        self.assertEqual(len(tb.take(tb.k > 0)), 2)

    def test_matrix_columns(self):
        row = (0.0, 7.0) + tuple(range(9)) + (0.1, 0.2, 0.3) + (1, 2, 3, 4) + (0.5, 1.0)
        tb = bagio.build_table('state', [row], 0.1)
        self.assertEqual(tb.A_BN.shape, (1, 3, 3))
        self.assertEqual(tb.A_BN[0, 1, 2], 5.0)  # row-major: index 1 * 3 + 2
        np.testing.assert_array_equal(tb.h_rw[0], [1, 2, 3, 4])
        self.assertEqual(tb.lit_fraction[0], 1.0)

    def test_empty(self):
        tb = bagio.build_table('torque', [], 0.1)
        self.assertEqual(len(tb), 0)


class StampTimeTest(unittest.TestCase):
    def test_round_like_python(self):
        # np.round(x, 6) is rint(x * 1e6) / 1e6 and differs from round(x, 6) where x * 1e6 is
        # within its rounding error of a half-integer: nanoseconds ending in 500 are such
        # stamps; round_like_python must equal Python's round everywhere.
        rng = np.random.RandomState(1)
        secs = rng.randint(0, 20000, 200000).astype(float)
        nsecs = rng.randint(0, 10 ** 9, 200000).astype(float)
        nsecs[::2] = nsecs[::2] // 1000 * 1000 + 500
        x = secs + 1e-9 * nsecs
        expected = [round(v, 6) for v in x.tolist()]
        self.assertTrue(np.any(np.round(x, 6) != expected))  # the case that matters occurs
        np.testing.assert_array_equal(bagio.round_like_python(x, 6), expected)

    def test_stamp_times_equal_stamp_time(self):
        class Stamp(object):
            def __init__(self, secs, nsecs):
                self.secs, self.nsecs = secs, nsecs

        epoch = 1727009040.0
        secs = np.array([1727009040, 1727009041, 1727012345, 1727022954], dtype=np.uint32)
        nsecs = np.array([0, 100000500, 999999999, 300000001], dtype=np.uint32)
        expected = [bagio.stamp_time(Stamp(int(s), int(n)), epoch) for s, n in zip(secs, nsecs)]
        np.testing.assert_array_equal(bagio.stamp_times(secs, nsecs, epoch), expected)


class GappedTest(unittest.TestCase):
    """Lines break at gaps of a series, measured against its own sampling step."""

    def test_one_hertz_series_of_a_ten_hertz_mission_is_not_all_gaps(self):
        # The default record profile keeps the torque command (hence the error angle) at
        # 1 Hz of sim time: 0, 1, 2, ... s with a 0.1 s control period.
        t = np.arange(0.0, 10.0, 1.0)
        gt, gy = figures._gapped(t, t * 2.0, 0.1)
        self.assertEqual(len(gt), len(t))
        self.assertFalse(np.any(np.isnan(gy)))

    def test_a_real_gap_still_breaks_the_line(self):
        t = np.concatenate([np.arange(0.0, 1.0, 0.1), np.arange(5.0, 6.0, 0.1)])
        gt, gy = figures._gapped(t, np.ones_like(t), 0.1)
        self.assertEqual(int(np.sum(np.isnan(gy))), 1)
        self.assertEqual(len(gt), len(t) + 1)


class ConfigTest(unittest.TestCase):
    def test_orbit_period(self):
        # docs/model.md "Orbit": a = 6878.137 km, mu = 398600.4418 km^3/s^2 -> 5676.98 s.
        self.assertAlmostEqual(config.orbit_period_s(6378.137, 398600.4418, 400.0, 600.0),
                               5676.98, delta=0.005)

    def test_epoch(self):
        # docs/model.md "Epoch, time, Earth rotation, Sun": 2024-09-22T12:44:00Z is UNIX 1727009040.
        self.assertEqual(config.epoch_unix_s('2024-09-22T12:44:00'), 1727009040.0)

    def test_project_config(self):
        cfg = config.load_config()
        # config/spacecraft.yaml: I = diag(1/30, 1/15, 13/150); actuators.yaml: 0.020 N m s.
        np.testing.assert_allclose(np.diag(cfg.inertia_kgm2), [1 / 30, 1 / 15, 13 / 150])
        self.assertEqual(cfg.wheel_max_momentum_nms, 0.020)
        self.assertEqual(cfg.control_period_s, 0.1)

    def test_missing_dir(self):
        with self.assertRaises(config.ConfigError) as ctx:
            config.load_config('/nonexistent/config')
        self.assertIn('spacecraft.yaml', str(ctx.exception))


if __name__ == '__main__':
    unittest.main()
