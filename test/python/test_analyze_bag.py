"""End-to-end test of scripts/analyze on small synthetic mission bags written here.

No ROS master: the message classes are generated from msg/*.msg with genmsg and genpy, the
bags are written with rosbag.Bag, and the analysis reads them back with the definitions
stored in the bags. The mission metrics come from the workspace's adcs_bag_metrics (the C++
MissionStatistics, as adcs_sim computes them), so the messages are ones the bridge accepts.
The synthetic mission has closed-form truth (see Mission).
"""

import heapq
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import types
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..', '..'))

import genmsg  # noqa: E402
import genmsg.msg_loader  # noqa: E402
import genpy  # noqa: E402
import genpy.dynamic  # noqa: E402
import rosbag  # noqa: E402

import adcs_names as names  # noqa: E402
from adcs_analysis import analysis  # noqa: E402
from adcs_analysis import bagfile  # noqa: E402
from adcs_analysis import bagio  # noqa: E402
from adcs_analysis import cli  # noqa: E402
from adcs_analysis import config  # noqa: E402

# The registry's topics at the root namespace, as a bag spells them.
TOPIC = types.SimpleNamespace(**{k.upper(): names.absolute(v) for k, v in names.topic.items()})

EPOCH = 1727009040  # docs/model.md "Epoch, time, Earth rotation, Sun": UNIX time of t0
DT = 0.1  # config/mission.yaml control_period_s
ORBIT_PERIOD_S = 5676.978  # config/orbit.yaml -> 2 pi sqrt(a^3 / mu)
TYPES = ['cubesat_adcs/TruthState', 'cubesat_adcs/Disturbances',
         'cubesat_adcs/StarTrackerMeasurement', 'cubesat_adcs/AttitudeEstimate',
         'cubesat_adcs/TorqueCommand', 'cubesat_adcs/ActuationRecord',
         'cubesat_adcs/ModeStatus', 'diagnostic_msgs/DiagnosticArray',
         'cubesat_adcs/MissionMetadata', 'cubesat_adcs/MissionStatus',
         'cubesat_adcs/RecorderStatus']


def message_classes(types=TYPES):
    """Python classes of types generated from the .msg files (project and system)."""
    search = {'cubesat_adcs': [os.path.join(ROOT, 'msg')]}
    for pkg in ('std_msgs', 'geometry_msgs', 'diagnostic_msgs'):
        search[pkg] = [os.path.join('/usr/share', pkg, 'msg')]
    ctx = genmsg.MsgContext.create_default()
    classes = {}
    for t in types:
        spec = genmsg.msg_loader.load_msg_by_type(ctx, t, search)
        genmsg.msg_loader.load_depends(ctx, spec, search)
        classes.update(genpy.dynamic.generate_dynamic(t, genmsg.compute_full_text(ctx, spec)))
    return classes


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


class Mission(object):
    """A 100 s synthetic mission with closed-form truth, at 10 Hz (ticks 0..1000).

    Modes: coarse 0-40 s, fine 40-50, SLEW 50-60, SUN 60-80, EARTH 80-90, DESAT 90-92,
    EARTH 92-100. |omega| = 12 exp(-t / 10) deg/s. True error angle per mode (A_TN =
    R1(alpha) A_BN): SLEW 10, SUN 0.5, EARTH 1, DESAT 2 deg. Estimate = R2(0.01 deg) A_BN, valid
    from 10 s. Star tracker invalid (gyro propagation) 70-75 s. Propellant 1e-5 kg/s to 50 s,
    then 1e-6 kg/s. h_rw = c t / 100. Eclipse 80-100 s. Lockstep: 2 late commands from 60 s,
    real-time factor 25. The recorder misses ticks 0-4 and 300-309.
    """

    T_END = 100.0
    MODES = [(0.0, 0), (40.0, 1), (50.0, 2), (60.0, 3), (80.0, 4), (90.0, 5), (92.0, 4)]
    ALPHA_DEG = {2: 10.0, 3: 0.5, 4: 1.0, 5: 2.0}
    EST_ERR_DEG = 0.01
    H_PEAK = [0.001, -0.002, 0.003, -0.004]
    RATE1, RATE2 = 1e-5, 1e-6
    MISSING = set(range(0, 5)) | set(range(300, 310))

    def mode(self, t):
        return [m for t0, m in self.MODES if t >= t0 - 1e-9][-1]

    def ticks(self):
        return [k for k in range(int(round(self.T_END / DT)) + 1) if k not in self.MISSING]

    def propellant(self, t):
        return self.RATE1 * min(t, 50.0) + self.RATE2 * max(t - 50.0, 0.0)




def stamp(k):
    return genpy.Time(EPOCH + k // 10, (k % 10) * 100000000)


def vec(cls, v):
    return cls(x=float(v[0]), y=float(v[1]), z=float(v[2]))


class FilteredBag(rosbag.Bag):
    """rosbag.Bag writing only the topics in keep (all if keep is None); options: of
    rosbag.Bag (compression, chunk_threshold)."""

    def __init__(self, path, keep, **options):
        rosbag.Bag.__init__(self, path, 'w', **options)
        self.keep = keep

    def write(self, topic, msg, t=None, raw=False, **kw):
        if self.keep is None or topic in self.keep:
            rosbag.Bag.write(self, topic, msg, t, raw, **kw)


def write_run_record(bag, c, end_tick, mission_state=2, recorder_state=2, reason='',
                     refused=0):
    """What a mission_recorder writes besides the topics: adcs/metadata (a 100 s run of 0.1 s
    ticks, the analysis' inputs), the final sim/mission_status (2 COMPLETE, 3 ABORTED) and the
    final adcs/recorder_status (2 CLOSED, 1 FAILED) with `refused` foreign commands."""
    meta = c['cubesat_adcs/MissionMetadata'](
        software_version='test', epoch_utc='2024-09-22T12:44:00', control_period=DT,
        duration=Mission.T_END, orbit_period=ORBIT_PERIOD_S, seed=1, actuators='jets',
        wheel_max_momentum=0.02, jet_thrust=0.0122,
        plant_config_yaml='spacecraft/inertia_kgm2: [0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1]')
    meta.header.stamp = stamp(0)
    bag.write(TOPIC.METADATA, meta, stamp(0))
    status = c['cubesat_adcs/MissionStatus'](state=mission_state, ticks_done=end_tick,
                                             ticks_total=1000, reason=reason or 'done')
    status.header.stamp = stamp(end_tick)
    bag.write(TOPIC.MISSION_STATUS, status, stamp(end_tick))
    rec = c['cubesat_adcs/RecorderStatus'](
        state=recorder_state, recorded_through=end_tick, final_tick=1000, bag='x.bag',
        reason=reason if recorder_state == 1 else '', topics=[TOPIC.ACTUATOR_COMMAND],
        written=[0], refused=[refused], ticks_missing=[0])
    rec.header.stamp = stamp(end_tick)
    bag.write(TOPIC.RECORDER_STATUS, rec, stamp(end_tick))


def write_bag(path, wheels, with_disturbances=True, with_diagnostics=True, keep=None,
              missing=None, record=None, **options):
    """Writes the synthetic Mission to path; wheels selects the actuator configuration, keep
    (a set of topics) drops every other topic, missing replaces Mission.MISSING (the ticks the
    recording lacks), record (write_run_record's options) adds what a recorder writes,
    options go to rosbag.Bag."""
    c = message_classes()
    Vector3, Point = c['geometry_msgs/Vector3'], c['geometry_msgs/Point']
    Quaternion = c['geometry_msgs/Quaternion']
    mission = Mission()
    if missing is not None:
        mission.MISSING = missing
    w_dir = np.array([2.0, -1.0, 2.0]) / 3.0  # unit vector
    with FilteredBag(path, keep, **options) as bag:
        if record is not None:
            write_run_record(bag, c, **record)
        for k_mode, (t0, mode) in enumerate(Mission.MODES):
            k = int(round(t0 / DT))
            m = c['cubesat_adcs/ModeStatus'](
                mode=mode, mode_name=names.MODES[mode], reason='synthetic',
                previous_mode=Mission.MODES[k_mode - 1][1] if k_mode else mode)
            m.header.stamp = stamp(k)
            bag.write(TOPIC.MODE, m, stamp(max(k, 5)))
        for k in mission.ticks():
            t = k * DT
            mode = mission.mode(t)
            A = rot_z(0.01 * t) @ rot_x(0.02 * t)
            w = np.radians(12.0 * math.exp(-t / 10.0)) * w_dir
            s = c['cubesat_adcs/TruthState'](tick=k, A_BN=list(A.ravel()),
                                             omega_BN_B=vec(Vector3, w),
                                             h_rw=[h * t / 100.0 for h in Mission.H_PEAK],
                                             propellant_used=mission.propellant(t),
                                             lit_fraction=0.0 if t >= 80.0 else 1.0,
                                             r_N=Point(x=7.0e6, y=0.0, z=0.0),
                                             sun_dir_N=vec(Vector3, [1.0, 0.0, 0.0]))
            s.header.stamp = stamp(k)
            bag.write(TOPIC.TRUTH_STATE, s, stamp(k))
            if with_disturbances:
                d = c['cubesat_adcs/Disturbances'](gravity_gradient=vec(Vector3, [1e-9, 0, 0]),
                                                   drag=vec(Vector3, [0, 1e-7, 0]),
                                                   magnetic=vec(Vector3, [0, 0, 1e-7]),
                                                   srp=vec(Vector3, [1e-8, 1e-8, 0]))
                d.header.stamp = stamp(k)
                bag.write(TOPIC.DISTURBANCES, d, stamp(k))
            blinded = 70.0 <= t < 75.0 - 1e-9
            star = [vec(Vector3, [0.0, 0.0, 1.0] if not blinded else [0.0, 0.0, 0.0])] * 3
            st = c['cubesat_adcs/StarTrackerMeasurement'](valid=not blinded, sun_in_fov=blinded,
                                                          v_N=star, s_B=star)
            st.header.stamp = stamp(k)
            bag.write(TOPIC.STAR_TRACKER, st, stamp(k))
            A_est = rot_y(math.radians(Mission.EST_ERR_DEG)) @ A
            est = c['cubesat_adcs/AttitudeEstimate'](attitude_valid=t >= 10.0,
                                                     source=2 if blinded else 1,
                                                     A_BN=list(A_est.ravel()),
                                                     orientation=Quaternion(w=1.0))
            est.header.stamp = stamp(k)
            bag.write(TOPIC.ATTITUDE, est, stamp(k))
            alpha = Mission.ALPHA_DEG.get(mode)
            A_TN = rot_x(math.radians(alpha)) @ A if alpha is not None else np.eye(3)
            target = 0 if mode < 2 else (1 if mode == 3 else 2)
            tc = c['cubesat_adcs/TorqueCommand'](mode=mode, actuators=1 if wheels and mode >= 2
                                                 else 0, target=target,
                                                 A_TN=list(A_TN.ravel()),
                                                 error_angle=math.radians(alpha or 0.0))
            tc.header.stamp = stamp(k)
            bag.write(TOPIC.TORQUE_COMMAND, tc, stamp(k))
            ac = c['cubesat_adcs/ActuationRecord'](jet_on=[k % 2 == 0, k % 3 == 0, False,
                                                           mode == 0], h_dot_rw=[0.0] * 4)
            ac.header.stamp = stamp(k)
            bag.write(TOPIC.APPLIED_COMMAND, ac, stamp(k))
            if with_diagnostics and k % 10 == 0:
                KV = c['diagnostic_msgs/KeyValue']
                status = c['diagnostic_msgs/DiagnosticStatus'](
                    name='truth_dynamics: lockstep', values=[
                        KV(key='tick', value=str(k)),
                        KV(key='late commands', value='2' if t >= 60.0 else '0'),
                        KV(key='rejected commands', value='0'),
                        KV(key='real-time factor', value='25')])
                other = c['diagnostic_msgs/DiagnosticStatus'](name='gyro: inputs')
                arr = c['diagnostic_msgs/DiagnosticArray'](status=[other, status])
                arr.header.stamp = stamp(k)
                bag.write(TOPIC.DIAGNOSTICS, arr, stamp(k))


class AnalyzeBagTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='adcs_analyze_test_')
        cls.wheels = os.path.join(cls.tmp, 'wheels.bag')
        cls.jets = os.path.join(cls.tmp, 'jets.bag')
        write_bag(cls.wheels, wheels=True)
        # the jets bag lacks /sim/disturbances and /diagnostics
        write_bag(cls.jets, wheels=False, with_disturbances=False, with_diagnostics=False)
        cls.out = os.path.join(cls.tmp, 'out')
        cls.log = []
        cls.status = cli.main([cls.wheels, cls.jets, '--out', cls.out], log=cls.log.append)
        with open(os.path.join(cls.out, 'metrics.json')) as f:
            cls.metrics = json.load(f)
        cls.by_config = dict((b['actuator_config'], b) for b in cls.metrics['bags'])
        with open(os.path.join(cls.out, 'summary.md')) as f:
            cls.summary = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_status_and_final_lines(self):
        # Both bags lack ticks 0-4 and 300-309: incomplete (4), everything written, and said.
        self.assertEqual(self.status, cli.EXIT_INCOMPLETE, '\n'.join(self.log))
        self.assertTrue(self.log[-5].startswith('figures (') and self.out in self.log[-5])
        self.assertIn('summary.md', self.log[-4])
        self.assertIn('metrics.json', self.log[-3])
        for line, bag in zip(self.log[-2:], (self.wheels, self.jets)):
            self.assertEqual(line, 'INCOMPLETE BAG %s: 15 of 1001 truth ticks missing (expected '
                             'from the last tick in the bag)' % bag)
        for b in self.metrics['bags']:
            self.assertFalse(b['recording']['complete'])
        self.assertIn('| recording complete | **NO**: 15 of 1001 truth ticks missing', self.summary)

    def test_every_png_exists_and_is_not_empty(self):
        expected = ['wheels_and_jets_fig2_disturbance_accelerations',
                    'wheels_and_jets_fig10_error_angle', 'wheels_and_jets_fig11_wheel_momenta',
                    'wheels_and_jets_propellant', 'wheels_and_jets_lockstep',
                    'jets_fig8_error_angle', 'jets_fig9_propellant',
                    'comparison_error_angle', 'comparison_propellant']
        for cfg in ('wheels_and_jets', 'jets'):
            expected += ['%s_%s' % (cfg, f) for f in (
                'fig4_omega_detumbling', 'fig5_omega_detumbling_zoom', 'fig6_dcm_detumbling',
                'fig7_jet_commands_detumbling', 'estimation_error', 'mode_timeline')]
        for name in expected:
            path = os.path.join(self.out, name + '.png')
            self.assertTrue(os.path.isfile(path), path)
            with open(path, 'rb') as f:
                self.assertEqual(f.read(8), b'\x89PNG\r\n\x1a\n', path)
            self.assertGreater(os.path.getsize(path), 5000, path)
        drawn = self.by_config['wheels_and_jets']['figures'] + self.by_config['jets'][
            'figures'] + self.metrics['comparison_figures']
        self.assertEqual(sorted(drawn), sorted(n + '.png' for n in expected))

    def test_missing_topics_named(self):
        jets = self.by_config['jets']
        self.assertEqual(sorted(jets['missing_topics']), [
            TOPIC.RECORDER_STATUS, TOPIC.DIAGNOSTICS, TOPIC.DISTURBANCES, TOPIC.MISSION_STATUS])
        self.assertIn('jets_fig3_disturbance_accelerations', jets['figures_not_drawn'])
        self.assertIn(TOPIC.DISTURBANCES, jets['figures_not_drawn'][
            'jets_fig3_disturbance_accelerations'])
        self.assertTrue(any(TOPIC.DISTURBANCES in line and 'figs 2/3' in line
                            for line in self.log))
        self.assertIn('no lockstep statistics: the bag has no /diagnostics topic', self.summary)
        self.assertIsNone(jets['lockstep'])
        self.assertIn('comparison_disturbance_accelerations not drawn', self.summary)

    def test_ticks_and_gaps(self):
        # ticks 0..1000 expected; 0-4 and 300-309 missing
        for b in self.metrics['bags']:
            self.assertEqual(b['ticks']['ticks_expected'], 1001)
            self.assertEqual(b['ticks']['ticks_in_bag'], 1001 - 15)
            np.testing.assert_allclose(b['ticks']['gaps'], [[0.0, 0.4], [30.0, 30.9]],
                                       atol=1e-9)
            # the summary's duration: to the end of the last tick (100 s + 0.1 s)
            self.assertAlmostEqual(b['duration_s'], 100.1, places=6)

    def test_detumble_metrics(self):
        # The summary's keys (adcs_sim --summary-json), computed by adcs_bag_metrics.
        for b in self.metrics['bags']:
            # 12 exp(-t / 10) < 1 for t > 10 ln 12 = 24.849 s: first tick 24.9 s
            self.assertAlmostEqual(b['detumble_time_s'], 24.9, places=6)
            # first SLEW tick 50 s (the figures' phase): 12 exp(-5) deg/s
            self.assertAlmostEqual(b['first_slew_t_s'], 50.0, places=6)
            self.assertAlmostEqual(b['rate_after_fine_deg_s'], 12 * math.exp(-5), places=6)

    def test_error_angle_per_mode(self):
        for b in self.metrics['bags']:
            # Every tick of a mode carries the same angle: mean = p95 = max (summary values
            # have 9 significant digits).
            for mode, alpha in ((names.mode.SLEW, 10.0), (names.mode.SUN_POINTING, 0.5),
                                (names.mode.EARTH_POINTING, 1.0), (names.mode.DESATURATION, 2.0)):
                name = names.MODES[mode]
                for q in ('mean', 'p95', 'max'):
                    self.assertAlmostEqual(b['%s_error_%s_deg' % (name, q)], alpha, places=6,
                                           msg=name)
            # ticks per mode x 0.1 s: SLEW 500-599, DESAT 900-919, coarse 5-399 minus 300-309
            self.assertAlmostEqual(b['SLEW_time_s'], 10.0, places=6)
            self.assertAlmostEqual(b['DESATURATION_time_s'], 2.0, places=6)
            self.assertAlmostEqual(b['DETUMBLE_COARSE_time_s'], 38.5, places=6)
            self.assertNotIn('DETUMBLE_COARSE_error_mean_deg', b)
            # after the slew: SUN 0.5 deg (ticks 600-799), EARTH 1 deg (800-899, 920-1000),
            # DESAT 2 deg (900-919)
            self.assertAlmostEqual(b['pointing_error_mean_deg'],
                                   (200 * 0.5 + 181 * 1.0 + 20 * 2.0) / 401, places=6)

    def test_propellant(self):
        for b in self.metrics['bags']:
            # final propellant of the state topic: 1e-5 * 50 + 1e-6 * 50 kg = 0.55 g (the bags
            # have no /actuators/command, so no rate is added for the last tick)
            self.assertAlmostEqual(b['propellant_total_g'], 0.55, places=9)
            self.assertAlmostEqual(b['propellant_detumble_g'], 0.5, places=9)
            # 0.05 g from the first SLEW tick (50 s) to the end of the last tick (100.1 s),
            # scaled to one orbit
            self.assertAlmostEqual(b['propellant_per_orbit_g'], 0.05 / 50.1 * ORBIT_PERIOD_S,
                                   places=6)

    def test_error_angles_per_tick_are_adcs_bag_metrics(self):
        # The figures' error angles come from adcs_bag_metrics --series (the C++ error angles):
        # the mission's alpha in each pointed mode where the tick's command is in the bag, the
        # estimate's 0.01 deg where it is valid (from 10 s); nan elsewhere.
        summary, note, s = analysis.mission_metrics(self.wheels, config.DEFAULT_CONFIG_DIR)
        self.assertIsNotNone(summary, note)
        ticks = Mission().ticks()
        np.testing.assert_array_equal(s['k'], ticks)
        np.testing.assert_allclose(s['t'], np.array(ticks) * DT, atol=1e-9)
        m = Mission()
        modes = [m.mode(k * DT) for k in ticks]
        np.testing.assert_array_equal(s['mode'], modes)
        alpha = np.array([m.ALPHA_DEG.get(mode, np.nan) for mode in modes])
        np.testing.assert_allclose(s['error_deg'], alpha, rtol=1e-6)
        est = np.where(np.array(ticks) >= 100, m.EST_ERR_DEG, np.nan)
        np.testing.assert_allclose(s['est_error_deg'], est, rtol=1e-6)

    def test_wheels_availability_estimation_lockstep(self):
        w = self.by_config['wheels_and_jets']
        np.testing.assert_allclose(w['peak_wheel_momentum_per_wheel_nms'],
                                   np.abs(Mission.H_PEAK), rtol=1e-12)
        self.assertAlmostEqual(w['peak_wheel_momentum_nms'], 0.004, places=9)
        # from 50 s: 501 samples, 70.0-74.9 s (50) invalid
        self.assertAlmostEqual(w['star_tracker_availability'], 451 / 501, places=8)
        self.assertEqual(w['gyro_propagation_intervals'], 1)
        # from the first SLEW tick (50 s) on, as the monitor and adcs_sim count it
        for q in ('mean', 'p95', 'max'):
            self.assertAlmostEqual(w['estimation_error_%s_deg' % q], Mission.EST_ERR_DEG,
                                   places=9)
        # every valid one (from 10 s): ticks 100..1000 minus the 10 missing ones
        self.assertEqual(w['estimation_error_all_deg']['n'], 901 - 10)
        self.assertEqual(w['lockstep']['late_commands'], 2)
        self.assertEqual(w['lockstep']['rejected_commands'], 0)
        self.assertAlmostEqual(w['lockstep']['real_time_factor_mean'], 25.0)

    def test_figures_drawn_in_this_process_are_the_same(self):
        # setUpClass drew them with the default --jobs (forked workers where there are CPUs)
        out = os.path.join(self.tmp, 'out_serial')
        log = []
        self.assertEqual(cli.main([self.wheels, self.jets, '--out', out, '--jobs', '1'],
                                  log=log.append), self.status, '\n'.join(log))
        self.assertEqual([line for line in log if 'read in' not in line and 'figures:' not in
                          line], [line.replace(self.out, out) for line in self.log
                                  if 'read in' not in line and 'figures:' not in line])
        pngs = sorted(n for n in os.listdir(self.out) if n.endswith('.png'))
        self.assertEqual(pngs, sorted(n for n in os.listdir(out) if n.endswith('.png')))
        for name in pngs:
            with open(os.path.join(self.out, name), 'rb') as f1, \
                    open(os.path.join(out, name), 'rb') as f2:
                self.assertEqual(f1.read(), f2.read(), name)

    def test_summary_side_by_side(self):
        self.assertIn('| quantity | wheels + jets | jets only | report |', self.summary)
        # The report column is the C++ kReportReference (adcs_bag_metrics --report-reference)
        # and the configured wheel limit, in summary.md and metrics.json.
        ref, why = analysis.report_reference()
        self.assertIsNone(why)
        self.assertEqual(sorted(ref), ['detumble_time', 'propellant_per_orbit', 'rate_after_fine'])
        self.assertIn('12.9 g jets only', ref['propellant_per_orbit'])
        for key in ('detumble_time', 'rate_after_fine', 'propellant_per_orbit'):
            self.assertIn(' | %s |' % ref[key], self.summary)
        self.assertIn(' | limit 0.020 |', self.summary)
        self.assertEqual(self.metrics['report_reference'],
                         dict(ref, wheel_momentum_limit_nms=0.02))
        self.assertIn('0.5500', self.summary)  # total propellant [g], 4 decimals

    def test_one_bag_with_only_state_and_modes(self):
        # default output directory <bag dir>/analysis; the figures needing only /sim/state
        # (and the modes) are drawn, every other one is named with its missing topic
        tmp = tempfile.mkdtemp(prefix='adcs_analyze_one_')
        try:
            bag = os.path.join(tmp, 'one.bag')
            write_bag(bag, wheels=True, keep={TOPIC.TRUTH_STATE, TOPIC.MODE}, missing=set())
            log = []
            self.assertEqual(cli.main([bag], log=log.append), cli.EXIT_OK, '\n'.join(log))
            out = os.path.join(tmp, 'analysis')
            with open(os.path.join(out, 'summary.md')) as f:
                summary = f.read()
            self.assertIn('## Results', summary)
            self.assertNotIn('Comparison', summary)
            with open(os.path.join(out, 'metrics.json')) as f:
                b = json.load(f)['bags'][0]
            # without /fsw/torque_command the configuration is unknown: prefix = bag stem
            self.assertEqual(b['actuator_config'], 'unknown')
            self.assertEqual(sorted(b['figures']), [
                'one_fig4_omega_detumbling.png', 'one_fig5_omega_detumbling_zoom.png',
                'one_fig6_dcm_detumbling.png', 'one_mode_timeline.png', 'one_propellant.png',
                'one_wheel_momenta.png'])
            self.assertIn(TOPIC.TORQUE_COMMAND, b['figures_not_drawn']['one_error_angle'])
            self.assertIn(TOPIC.APPLIED_COMMAND,
                          b['figures_not_drawn']['one_fig7_jet_commands_detumbling'])
            # the modes come from /fsw/mode alone: first SLEW at 50 s, 0.5 g before it; no
            # error angle without the commands' targets
            self.assertAlmostEqual(b['first_slew_t_s'], 50.0, places=6)
            self.assertAlmostEqual(b['propellant_detumble_g'], 0.5, places=9)
            self.assertAlmostEqual(b['SLEW_time_s'], 10.0, places=6)
            self.assertEqual(b['SLEW_error_max_deg'], 0.0)
            for topic in (TOPIC.DISTURBANCES, TOPIC.ATTITUDE, TOPIC.DIAGNOSTICS):
                self.assertIn(topic, summary)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class CompletenessTest(unittest.TestCase):
    """A bag holds its whole run or the analysis says so (summary, metrics.json, console) and
    exits 4: the expected ticks come from the configured duration (adcs/metadata: 100 s of
    0.1 s ticks = ticks 0..1000), not from the bag's last tick."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='adcs_complete_test_')

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def analyse(self, name, **bag_options):
        path = os.path.join(self.tmp, name + '.bag')
        write_bag(path, wheels=False, with_disturbances=False, **bag_options)
        log = []
        status = cli.main([path, '--out', os.path.join(self.tmp, name), '--jobs', '1'],
                          log=log.append)
        with open(os.path.join(self.tmp, name, 'metrics.json')) as f:
            metrics = json.load(f)['bags'][0]
        with open(os.path.join(self.tmp, name, 'summary.md')) as f:
            summary = f.read()
        return status, log, metrics, summary

    def test_a_whole_run_is_complete(self):
        status, log, m, summary = self.analyse('whole', missing=set(), record={'end_tick': 1000})
        self.assertEqual(status, cli.EXIT_OK, '\n'.join(log))
        self.assertEqual(m['recording'], {'complete': True, 'problems': [], 'refused': {},
                                          'recorder_state': 2})
        self.assertEqual(m['ticks']['ticks_expected'], 1001)
        self.assertIn('| recording complete | yes |', summary)

    def test_a_cut_tail_is_missing_ticks(self):
        # The bag ends at 60 s (ticks 601..1000 lost): counted from the metadata's 100 s, not
        # "0 missing" from the last tick.
        status, log, m, summary = self.analyse('cut', missing=set(range(601, 1001)),
                                               record={'end_tick': 1000})
        self.assertEqual(status, cli.EXIT_INCOMPLETE)
        self.assertEqual(m['ticks']['ticks_missing'], 400)
        self.assertEqual(m['recording']['problems'], [
            '400 of 1001 truth ticks missing (expected from the configured duration)'])
        self.assertIn('INCOMPLETE BAG', log[-1])
        self.assertIn('**NO**: 400 of 1001 truth ticks missing', summary)

    def test_a_failed_recording_and_an_aborted_mission_say_why(self):
        reason = 'cannot write the bag x.bag: its file system is full'
        status, _, m, summary = self.analyse(
            'failed', missing=set(range(401, 1001)),
            record={'end_tick': 400, 'mission_state': 3, 'recorder_state': 1, 'reason': reason})
        self.assertEqual(status, cli.EXIT_INCOMPLETE)
        self.assertEqual(m['recording']['problems'], [
            '600 of 1001 truth ticks missing (expected from the configured duration)',
            'the mission aborted at tick 400: ' + reason,
            'the recording failed: ' + reason])
        self.assertEqual(m['recording']['recorder_state'], 1)
        self.assertIn('INCOMPLETE: the recording failed: ' + reason, summary)

    def test_refused_commands_are_counted_not_recorded(self):
        status, log, m, summary = self.analyse('refused', missing=set(),
                                               record={'end_tick': 1000, 'refused': 941})
        self.assertEqual(status, cli.EXIT_OK)  # refused messages do not make a bag incomplete
        self.assertEqual(m['recording']['refused'], {TOPIC.ACTUATOR_COMMAND: 941})
        self.assertIn('941 message(s) from publishers other than the topic\'s own were refused',
                      summary)

    def test_a_recorded_bag_without_the_final_status_did_not_end_normally(self):
        path = os.path.join(self.tmp, 'unended.bag')
        write_bag(path, wheels=False, missing=set(), record={'end_tick': 1000})
        # the same bag without its final adcs/recorder_status (a recorder that was killed)
        with rosbag.Bag(path) as src, rosbag.Bag(path + '.cut', 'w') as dst:
            for topic, msg, t in src.read_messages(raw=True):
                if topic != TOPIC.RECORDER_STATUS:
                    dst.write(topic, msg, t, raw=True)
        log = []
        self.assertEqual(cli.main([path + '.cut', '--out', os.path.join(self.tmp, 'unended'),
                                   '--jobs', '1'], log=log.append), cli.EXIT_INCOMPLETE)
        self.assertIn('the bag has no final recorder status', log[-1])


class IndexedReaderTest(unittest.TestCase):
    """bagio reads bags with bagfile (numpy decoding): every value must be rosbag's."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='adcs_bagfile_test_')

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assert_same_reading(self, path):
        """bagio's two readers give the same rows, transitions, counts and times."""
        fast, fast_rows = bagio._read_indexed(path, EPOCH)
        slow, slow_rows = bagio._read_with_rosbag(path, EPOCH)
        self.assertEqual(sorted(fast_rows), sorted(slow_rows))
        for name in slow_rows:
            # exact: the same floats (NaN where rosbag has NaN)
            np.testing.assert_array_equal(np.asarray(fast_rows[name], dtype=float),
                                          np.asarray(slow_rows[name], dtype=float), name)
        self.assertEqual([vars(tr) for tr in fast.transitions],
                         [vars(tr) for tr in slow.transitions])
        for attr in ('counts', 'missing', 'unusable', 'bag_start_s', 'bag_end_s'):
            self.assertEqual(getattr(fast, attr), getattr(slow, attr), attr)
        self.assertEqual(bagio.read_bag(path, DT, EPOCH).reader, 'bagfile')

    def test_compressions_and_chunks(self):
        # small chunks: many chunks, a connection record in each one
        for compression in ('none', 'lz4', 'bz2'):
            path = os.path.join(self.tmp, '%s.bag' % compression)
            write_bag(path, wheels=True, compression=compression, chunk_threshold=20000)
            self.assertGreater(len(bagfile.BagFile(path).chunks), 10)
            self.assert_same_reading(path)

    def test_topics_missing(self):
        path = os.path.join(self.tmp, 'missing.bag')
        write_bag(path, wheels=False, with_disturbances=False, with_diagnostics=False)
        self.assert_same_reading(path)

    def test_two_connections_on_a_topic(self):
        # rosbag.Bag writes one connection per topic: /sim/statX is renamed /sim/state in the
        # file. Its messages come at the same receive times and on the same ticks as the
        # /sim/state ones, some out of order: rosbag's merge decides which one a tick keeps.
        c = message_classes()
        path = os.path.join(self.tmp, 'two.bag')
        with rosbag.Bag(path, 'w', chunk_threshold=2000) as bag:
            for i, k in enumerate([0, 1, 2, 3, 5, 4, 6, 7, 9, 8]):
                for topic, tick in ((TOPIC.TRUTH_STATE, k), ('/sim/statX', 100 + k)):
                    s = c['cubesat_adcs/TruthState'](tick=tick, h_rw=[0.0] * 4)
                    s.header.stamp = stamp(k if i % 3 else k + 1)
                    bag.write(topic, s, stamp(i // 2))
        with open(path, 'rb') as f:
            data = f.read()
        with open(path, 'wb') as f:
            f.write(data.replace(b'topic=/sim/statX', b'topic=/sim/state'))
        self.assertEqual(len(rosbag.Bag(path).get_type_and_topic_info().topics), 1)
        self.assert_same_reading(path)

    def test_attitude_recorded_before_the_mekf(self):
        # its definition has neither gyro_bias_B nor attitude_covariance: zeros in both readers
        msg_type = 'cubesat_adcs/AttitudeEstimate'
        text = message_classes([msg_type])[msg_type]._full_text  # what a bag stores
        new_fields = ('geometry_msgs/Vector3 gyro_bias_B', 'float64[9] attitude_covariance')
        old_text = '\n'.join(line for line in text.splitlines()
                             if not line.startswith(new_fields))
        self.assertLess(len(old_text), len(text))
        Estimate = genpy.dynamic.generate_dynamic(msg_type, old_text)[msg_type]
        path = os.path.join(self.tmp, 'old_attitude.bag')
        with rosbag.Bag(path, 'w', compression='lz4') as bag:
            for k in range(20):
                est = Estimate(attitude_valid=k > 5, source=1, A_BN=[float(k)] * 9,
                               time_since_fix=0.1 * k)
                est.header.stamp = stamp(k)
                bag.write(TOPIC.ATTITUDE, est, stamp(k))
        self.assert_same_reading(path)
        attitude = bagio.read_bag(path, DT, EPOCH).tables['attitude']
        self.assertFalse(np.any(attitude.attitude_covariance))
        self.assertEqual(attitude.A_BN[7, 2, 1], 7.0)

    def test_metadata(self):
        c = message_classes(['cubesat_adcs/MissionMetadata'])
        path = os.path.join(self.tmp, 'metadata.bag')
        meta = c['cubesat_adcs/MissionMetadata'](software_version='v', epoch_utc='2024',
                                                 control_period=0.1, seed=7,
                                                 actuators='jets', plant_config_yaml='a: 1')
        with rosbag.Bag(path, 'w', compression='lz4') as bag:
            bag.write(bagio.METADATA_TOPIC, meta, stamp(0))
        expected = bagio._first_rosbag_message(path, bagio.METADATA_TOPIC)
        self.assertEqual(bagio.read_metadata(path),
                         dict((f, getattr(expected, f)) for f in bagio.METADATA_FIELDS))
        self.assertEqual(bagio.read_metadata(path)['seed'], 7)

    def test_index_entry_at_a_connection_record(self):
        # rosbag skips connection records at an index offset (other writers put them there)
        def record(fields, data):
            header = b''.join(struct.pack('<I', len(k) + 1 + len(v)) + k + b'=' + v
                              for k, v in fields)
            return (struct.pack('<I', len(header)) + header + struct.pack('<I', len(data))
                    + data)
        connection = record([(b'topic', b'/t'), (b'op', b'\x07'), (b'conn', b'\0' * 4)],
                            b'connection header')
        message = record([(b'time', b'\0' * 8), (b'conn', b'\0' * 4), (b'op', b'\x02')],
                         b'message')
        buf = np.frombuffer(connection + message + message, np.uint8)
        pos, size = bagfile._message_data(buf, [0, len(connection) + len(message)])
        self.assertEqual([buf[p:p + n].tobytes() for p, n in zip(pos, size)],
                         [b'message', b'message'])
        with self.assertRaises(bagfile.Unsupported):
            bagfile._message_data(buf, [1])

    def test_merge_order_is_heapq_merge(self):
        times = [np.array([5, 1, 3, 3]), np.array([3, 0, 9]), np.array([3])]
        entries = [[(t, (i, j)) for j, t in enumerate(ts)] for i, ts in enumerate(times)]
        expected = [e for _, e in heapq.merge(*entries, key=lambda e: e[0])]
        flat = [e for es in entries for _, e in es]
        self.assertEqual([flat[i] for i in bagfile._merge_order(times)], expected)


class UnreadableBagTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='adcs_analyze_bad_')
        good = os.path.join(cls.tmp, 'good.bag')
        write_bag(good, wheels=True, with_disturbances=False)
        cls.truncated = os.path.join(cls.tmp, 'truncated.bag')
        with open(good, 'rb') as f:
            data = f.read()
        with open(cls.truncated, 'wb') as f:
            f.write(data[:len(data) // 3])
        cls.text = os.path.join(cls.tmp, 'notes.bag')
        with open(cls.text, 'w') as f:
            f.write('this is not a bag\n')

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_cli(self, bag):
        log = []
        status = cli.main([bag, '--out', os.path.join(self.tmp, 'out')], log=log.append)
        return status, [line for line in log if line.startswith('error:')]

    def test_truncated(self):
        status, errors = self.run_cli(self.truncated)
        self.assertEqual(status, 1)
        self.assertIn('rosbag reindex', errors[0])
        self.assertIn('unindexed', errors[0])
        self.assertEqual(len(errors[0].splitlines()), 1)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, 'out', 'summary.md')))

    def test_text_file_and_missing_file(self):
        for bag in (self.text, os.path.join(self.tmp, 'absent.bag')):
            status, errors = self.run_cli(bag)
            self.assertEqual(status, 1)
            self.assertIn(bag, errors[0])

    def test_script_prints_no_traceback(self):
        p = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'analyze'),
                            self.truncated, '--out', os.path.join(self.tmp, 'out2')],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=60)
        self.assertEqual(p.returncode, 1)
        self.assertNotIn('Traceback', p.stdout + p.stderr)
        self.assertIn('rosbag reindex', p.stdout)


if __name__ == '__main__':
    unittest.main()
