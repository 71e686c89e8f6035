"""adcs_campaign end to end with the real adcs_sim (short runs, fixed seeds: deterministic).

  - the spec is validated before anything runs (errors name the key, nothing is created);
  - the dispersions reach the truth (read back from adcs_sim --config-out) with the requested
    distributions, and the flight software keeps the nominal values;
  - results do not depend on the engine: embedded pool with 1 and 2 workers and a Dask
    LocalCluster on the loopback give identical tables, and `rerun` reproduces a run's
    metrics bit for bit;
  - a campaign whose driver is killed (SIGKILL) mid-way and resumed equals a clean one;
  - failing runs are kept as FAILED rows with their error, and a requirement that fails is
    reported FAIL with the runs that break it; `--resume` runs timed-out runs again and keeps
    the others;
  - on a real Dask cluster started the README's way (scripts/adcs_dask_scheduler and
    scripts/adcs_dask_worker on 127.0.0.1, a plain environment, a private TMPDIR): a worker
    that cannot import adcs_campaign, no worker, and the scheduler gone are engine failures
    (exit 3, the engine's reason, FAILED rows of kind engine that no requirement counts);
    `--resume` runs them; a worker killed mid-run leaves the table equal to the local pool's;
    every listener is on 127.0.0.1; nothing is left in TMPDIR.
The verdict statistics (Clopper-Pearson) are tested on synthetic rows in test_requirements.py.
"""

import json
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest
import unittest.mock

import numpy as np
import psutil
import yaml

import adcs_campaign
from adcs_campaign import campaign, paths, rotations, runner
from adcs_campaign import spec as spec_mod
from adcs_campaign.baseconfig import BaseConfig
from adcs_campaign.errors import SpecError
from adcs_campaign.storage import Store

CLI = os.path.join(paths.SOURCE_ROOT, 'scripts', 'adcs_campaign')
PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(adcs_campaign.__file__)))
ENV = dict(os.environ, PYTHONPATH=os.pathsep.join(
    [PACKAGE_PARENT] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]),
    PATH='/usr/bin:' + os.environ.get('PATH', ''))
BASE = BaseConfig.from_directory(paths.default_config_dir())

# Many parameters at once, each with a distribution whose moments the test knows.
APPLIED = {
    'name': 'applied', 'seed': 11, 'mission': {'duration_s': 60},
    'dispersions': {
        'initial_rate_deg_s': {'dist': 'normal', 'mean': [10.0, -8.0, 6.0], 'sigma': 2.0},
        'initial_attitude': {'dist': 'uniform_rotation'},
        'initial_wheel_momentum_nms': {'dist': 'uniform', 'low': -0.005, 'high': 0.005},
        'inertia_principal_kgm2': {'dist': 'normal', 'sigma_fraction': 0.05, 'truncate': 3},
        'inertia_rotation_deg': {'dist': 'uniform_rotation', 'sigma_deg': 2.0},
        'com_m': {'dist': 'normal', 'sigma': 0.005},
        'residual_dipole_am2': {'dist': 'normal', 'sigma_fraction': 0.5, 'truncate': 2},
        'drag_coefficient': {'dist': 'uniform', 'low': 1.8, 'high': 2.4},
        'srp_rho_s': {'dist': 'normal', 'sigma': 0.05, 'truncate': 3},
        'srp_rho_d': {'dist': 'uniform', 'low': 0.0, 'high': 0.2},
        'density_scale': {'dist': 'log_uniform', 'low': 0.5, 'high': 2.0},
        'gyro_arw_deg_sqrt_h': {'dist': 'normal', 'sigma_fraction': 0.2, 'truncate': 3},
        'gyro_rrw_deg_h_sqrt_h': {'dist': 'uniform', 'low': 0.2, 'high': 0.4},
        'gyro_initial_bias_deg_h': {'dist': 'normal', 'mean': 0.0, 'sigma': 1.0},
        'star_tracker_accuracy_deg': {'dist': 'normal', 'sigma_fraction': 0.2, 'truncate': 3},
        'star_tracker_misalignment_deg': {'dist': 'uniform_rotation', 'sigma_deg': 0.01},
        'jet_thrust_scale': {'dist': 'normal', 'sigma': 0.05, 'truncate': 3},
        'jet_misalignment_deg': {'dist': 'normal', 'sigma': 0.5},
        'jet_position_m': {'dist': 'normal', 'sigma': [0.001, 0.002, 0.001]},
        'wheel_max_torque_nm': {'dist': 'normal', 'sigma_fraction': 0.05, 'truncate': 3},
        'wheel_max_momentum_nms': {'dist': 'uniform', 'low': 0.019, 'high': 0.021},
        'epoch_window_s': {'dist': 'uniform', 'low': 0, 'high': 31557600},
    }}
APPLIED_RUNS = 40
TRUNC3 = 0.9866  # standard deviation of a unit normal truncated at +-3 sigma
TRUNC2 = 0.8796  # ... at +-2 sigma


def write_spec(directory, doc, name='spec.yaml'):
    path = os.path.join(directory, name)
    with open(path, 'w') as f:
        yaml.safe_dump(doc, f)
    return path


def cli(*args, check=True, env=ENV):
    p = subprocess.run([sys.executable, CLI] + [str(a) for a in args], env=env,
                       stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
    if check and p.returncode != 0:
        raise AssertionError('adcs_campaign %s: exit %d\n%s%s' % (' '.join(map(str, args)),
                                                                   p.returncode, p.stdout,
                                                                   p.stderr))
    return p


def run(spec_path, runs, out, **kw):
    kw.setdefault('report', False)
    kw.setdefault('quiet', True)
    return campaign.run_campaign(spec_path, runs, out, log=lambda m: None, **kw)


def column(rows, name):
    return np.array([r[name] for r in rows], dtype=float)


def columns(rows, stem, n):
    from adcs_campaign.dispersions import suffixes
    return np.array([[r[stem + s] for s in suffixes(n)] for r in rows], dtype=float)


class CampaignTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='test_campaign_')

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def dir(self, name):
        return os.path.join(self.tmp, name)


class TestValidation(CampaignTest):
    def rejects(self, doc, key, text=''):
        path = write_spec(self.tmp, doc, 'bad.yaml')
        with self.assertRaises(SpecError) as ctx:
            spec_mod.load(path)
        self.assertTrue(str(ctx.exception).startswith(key + ':'), str(ctx.exception))
        self.assertIn(text, str(ctx.exception))

    def test_bad_specs_are_rejected_naming_the_key(self):
        ok = {'seed': 1, 'mission': {'duration_s': 60}}
        disp = lambda **d: dict(ok, dispersions=d)  # noqa: E731
        self.rejects(dict(ok, sede=1), 'sede', 'unknown key')
        self.rejects(dict(ok, mission={'duration_s': 60, 'actuator': 'jets'}),
                     'mission.actuator', 'unknown key')
        self.rejects(dict(ok, mission={'duration_s': -5}), 'mission.duration_s', 'positive')
        self.rejects(dict(ok, seed='x'), 'seed', 'integer')
        self.rejects(disp(initial_spin_deg_s={'dist': 'normal', 'sigma': 1}),
                     'dispersions.initial_spin_deg_s', 'unknown parameter')
        self.rejects(disp(inertia_principal_kgm2={'dist': 'normal', 'sigma': -0.1,
                                                  'truncate': 3}),
                     'dispersions.inertia_principal_kgm2.sigma', 'must be non-negative, got -0.1')
        self.rejects(disp(com_m={'dist': 'normal', 'sigma': 'big'}),
                     'dispersions.com_m.sigma', 'finite number')
        self.rejects(disp(com_m={'dist': 'normal', 'sigma': [1, 2]}),
                     'dispersions.com_m.sigma', 'list of 3')
        self.rejects(disp(com_m={'dist': 'gauss', 'sigma': 1}), 'dispersions.com_m.dist')
        self.rejects(disp(com_m={'dist': 'normal', 'sigma': 1, 'width': 2}),
                     'dispersions.com_m.width', 'unknown key')
        self.rejects(disp(drag_coefficient={'dist': 'uniform', 'low': 2.5, 'high': 2.0}),
                     'dispersions.drag_coefficient.low', 'below high')
        self.rejects(disp(density_scale={'dist': 'log_uniform', 'low': 0.0, 'high': 2.0}),
                     'dispersions.density_scale.low')
        self.rejects(disp(density_scale={'dist': 'normal', 'sigma': 0.5}),
                     'dispersions.density_scale.truncate', 'outside')
        self.rejects(disp(inertia_principal_kgm2={'dist': 'normal', 'mean': [0.01, 0.02, 0.1],
                                                  'sigma': 0.001, 'truncate': 3}),
                     'dispersions.inertia_principal_kgm2.mean', 'triangle inequality')
        self.rejects(disp(inertia_principal_kgm2={'dist': 'normal', 'mean': [-0.01, 0.06, 0.06],
                                                  'sigma': 0.001, 'truncate': 3}),
                     'dispersions.inertia_principal_kgm2.mean', 'positive definite')
        self.rejects(disp(star_tracker_misalignment_deg={'dist': 'uniform_rotation'}),
                     'dispersions.star_tracker_misalignment_deg.sigma_deg')
        self.rejects(dict(ok, requirements={'detumble_time_s': {'p100': '< 3000'}}),
                     'requirements.detumble_time_s.p100', 'between 0 and 100')
        self.rejects(dict(ok, requirements={'detumble_time_s': {'p99': '< 3000',
                                                                'confidence': 1.5}}),
                     'requirements.detumble_time_s.confidence', 'probability')
        self.rejects(dict(ok, confidence=0), 'confidence', 'probability')
        self.rejects(dict(ok, requirements={'detumble_time_s': {'p99': '3000'}}),
                     'requirements.detumble_time_s.p99', 'OP VALUE')
        self.rejects(dict(ok, requirements={'tumble_time_s': {'max': '< 1'}}),
                     'requirements.tumble_time_s', 'unknown metric')
        self.rejects(dict(ok, requirements={'sun_pointing_error_steady_deg': {'p95': '< 1'}}),
                     'requirements.sun_pointing_error_steady_deg.p95', 'p95_of_p95')

    def test_cli_rejects_before_any_run(self):
        bad = dict(APPLIED, dispersions={'inertia_principal_kgm2': {
            'dist': 'normal', 'sigma': -0.1, 'truncate': 3}})
        out = self.dir('rejected')
        p = cli('run', '--spec', write_spec(self.tmp, bad, 'neg.yaml'), '--runs', 3, '--out',
                out, check=False)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn('dispersions.inertia_principal_kgm2.sigma: must be non-negative, got -0.1',
                      p.stderr)
        self.assertFalse(os.path.exists(out), 'nothing may be created for an invalid spec')

    def test_spec_numbers_in_exponent_form_are_numbers(self):
        path = os.path.join(self.tmp, 'exp.yaml')
        with open(path, 'w') as f:
            f.write('seed: 1\nmission: {duration_s: 6e1}\n'
                    'dispersions: {com_m: {dist: normal, sigma: 1e-3}}\n')
        s = spec_mod.load(path)
        self.assertEqual(s.mission['duration_s'], 60.0)
        self.assertEqual(list(s.dispersions['com_m'].dist.sigma), [1e-3] * 3)


class TestDispersionsApplied(CampaignTest):
    """40 runs of 60 s: the truth's configuration as adcs_sim used it (plant view of
    --config-out) has the requested distribution; the flight software's is nominal."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.out = os.path.join(cls.tmp, 'applied')
        run(write_spec(cls.tmp, APPLIED), APPLIED_RUNS, cls.out)
        store = Store(cls.out)
        cls.rows = store.rows()
        cls.configs = [json.loads(store.blobs(r['run_id'])['config_out_json']) for r in cls.rows]
        store.close()

    def assertMoments(self, x, mean, sigma, name):
        x = np.asarray(x, dtype=float)
        n = x.shape[0]
        self.assertTrue(np.all(np.abs(x.mean(axis=0) - mean) < 4.0 * np.asarray(sigma)
                               / np.sqrt(n) + 1e-15), '%s mean %s, expected %s (sigma %s)'
                        % (name, x.mean(axis=0), mean, sigma))
        ratio = x.std(axis=0, ddof=1) / np.asarray(sigma)
        self.assertTrue(np.all((ratio > 0.55) & (ratio < 1.45)),
                        '%s std / sigma = %s' % (name, ratio))

    def test_every_run_ok_and_checked(self):
        self.assertEqual(len(self.rows), APPLIED_RUNS)
        self.assertEqual([r['status'] for r in self.rows], ['OK'] * APPLIED_RUNS,
                         [r['error'] for r in self.rows if r['error']])
        self.assertEqual(len(set(r['seed'] for r in self.rows)), APPLIED_RUNS)
        self.assertEqual([r['used_mission__seed'] for r in self.rows],
                         [r['seed'] for r in self.rows])

    def test_vectors_and_scalars(self):
        rows, P = self.rows, BASE.plant
        rate = columns(rows, 'used_mission__initial_rate_deg_s', 3)
        self.assertMoments(rate, [10.0, -8.0, 6.0], [2.0] * 3, 'initial rate')
        np.testing.assert_array_equal(rate, columns(rows, 'in_initial_rate_deg_s', 3))
        self.assertMoments(columns(rows, 'used_mission__initial_wheel_momentum_nms', 4),
                           [0.0] * 4, [0.01 / np.sqrt(12)] * 4, 'wheel momentum')
        self.assertMoments(columns(rows, 'used_spacecraft__com_m', 3), P['spacecraft/com_m'],
                           [0.005] * 3, 'com')
        dip = np.array(P['spacecraft/residual_dipole_am2'])
        self.assertMoments(columns(rows, 'used_spacecraft__residual_dipole_am2', 3), dip,
                           0.5 * dip * TRUNC2, 'dipole')
        self.assertMoments(column(rows, 'used_spacecraft__drag_coefficient'), 2.1,
                           0.6 / np.sqrt(12), 'drag')
        logd = np.log(column(rows, 'used_environment__atmosphere__density_scale'))
        self.assertMoments(logd, 0.0, np.log(4.0) / np.sqrt(12), 'log density scale')
        arw = P['sensors/gyro/arw_deg_sqrt_h']
        self.assertMoments(column(rows, 'used_sensors__gyro__arw_deg_sqrt_h'), arw,
                           0.2 * arw * TRUNC3, 'ARW')
        self.assertMoments(column(rows, 'used_sensors__gyro__rrw_deg_h_sqrt_h'), 0.3,
                           0.2 / np.sqrt(12), 'RRW')
        self.assertMoments(columns(rows, 'used_sensors__gyro__initial_bias_deg_h', 3),
                           [0.0] * 3, [1.0] * 3, 'gyro bias')
        acc = P['sensors/star_tracker/accuracy_deg']
        self.assertMoments(column(rows, 'used_sensors__star_tracker__accuracy_deg'), acc,
                           0.2 * acc * TRUNC3, 'star tracker accuracy')
        thrust = column(rows, 'used_actuators__jets__thrust_n') / P['actuators/jets/thrust_n']
        self.assertMoments(thrust, 1.0, 0.05 * TRUNC3, 'thrust scale')
        tq = P['actuators/wheels/max_torque_nm']
        self.assertMoments(column(rows, 'used_actuators__wheels__max_torque_nm'), tq,
                           0.05 * tq * TRUNC3, 'wheel torque')
        self.assertMoments(column(rows, 'used_actuators__wheels__max_momentum_nms'), 0.02,
                           0.002 / np.sqrt(12), 'wheel momentum limit')

    def test_per_unit_parameters(self):
        rows, P = self.rows, BASE.plant
        for s in BASE.names('spacecraft/surfaces'):
            self.assertMoments(column(rows, 'used_spacecraft__surfaces__%s__rho_s' % s),
                               P['spacecraft/surfaces/%s/rho_s' % s], 0.05 * TRUNC3, s)
            self.assertMoments(column(rows, 'used_spacecraft__surfaces__%s__rho_d' % s), 0.1,
                               0.2 / np.sqrt(12), s)
        for j in BASE.names('actuators/jets'):
            k = 'actuators/jets/%s/' % j
            self.assertMoments(column(rows, 'used_' + k.replace('/', '__') + 'inclination_deg'),
                               P[k + 'inclination_deg'], 0.5, j + ' inclination')
            self.assertMoments(columns(rows, 'used_' + k.replace('/', '__') + 'position_m', 3),
                               P[k + 'position_m'], [0.001, 0.002, 0.001], j + ' position')

    def test_rotations_and_inertia(self):
        P = BASE.plant
        A0 = np.array(P['sensors/star_tracker/a_b_s']).reshape(3, 3)
        mis = [np.degrees(rotations.to_rotvec(np.array(c['plant']['sensors/star_tracker/a_b_s'])
                                              .reshape(3, 3) @ A0.T)) for c in self.configs]
        self.assertMoments(mis, [0.0] * 3, [0.01] * 3, 'star tracker misalignment [deg]')
        att = np.array([c['plant']['mission/initial_attitude_A_BN'] for c in self.configs])
        for A in att:
            self.assertTrue(rotations.is_rotation(A, 1e-12))
        self.assertMoments(att, [0.0] * 9, [np.sqrt(1.0 / 3.0)] * 9, 'uniform attitude')
        p0 = np.sort(np.diag(np.array(P['spacecraft/inertia_kgm2']).reshape(3, 3)))
        principal, tilt = [], []
        for c in self.configs:
            I = np.array(c['plant']['spacecraft/inertia_kgm2']).reshape(3, 3)
            self.assertTrue(np.array_equal(I, I.T))
            w, V = np.linalg.eigh(I)
            self.assertTrue(w[0] > 0 and w[0] + w[1] >= w[2])
            principal.append(w)
            V = V * np.sign(np.diag(V))  # nominal axes are x, y, z in ascending order
            tilt.append(np.degrees(rotations.to_rotvec(V)))
        self.assertMoments(principal, p0, 0.05 * p0 * TRUNC3, 'principal moments')
        self.assertMoments(tilt, [0.0] * 3, [2.0] * 3, 'principal axes rotation [deg]')

    def test_epoch_on_both_sides_and_onboard_nominal(self):
        import datetime
        t0 = datetime.datetime.strptime(BASE.plant['mission/epoch_utc'], '%Y-%m-%dT%H:%M:%S')
        offsets = []
        for r, c in zip(self.rows, self.configs):
            epoch = c['plant']['mission/epoch_utc']
            self.assertEqual(c['onboard']['mission/epoch_utc'], epoch)
            t = datetime.datetime.strptime(epoch, '%Y-%m-%dT%H:%M:%S')
            offsets.append((t - t0).total_seconds())
            self.assertEqual(offsets[-1], r['in_epoch_window_s'])
        self.assertMoments(offsets, 31557600 / 2.0, 31557600 / np.sqrt(12), 'epoch offset')
        dispersed = [k for k in self.configs[0]['plant']
                     if k != 'mission/epoch_utc' and k != 'mission/seed'
                     and any(self.configs[0]['plant'][k] != c['plant'][k]
                             for c in self.configs[1:])]
        self.assertGreaterEqual(len(dispersed), 30)
        for c in self.configs:
            for k in dispersed:
                self.assertEqual(c['onboard'][k], BASE.onboard[k], k)


SMALL = {
    'name': 'small', 'seed': 5, 'mission': {'duration_s': 300},
    'dispersions': {
        'initial_rate_deg_s': {'dist': 'normal', 'sigma': 1.0, 'truncate': 3},
        'inertia_principal_kgm2': {'dist': 'normal', 'sigma_fraction': 0.02, 'truncate': 3},
        'com_m': {'dist': 'normal', 'sigma': 0.002},
        'jet_thrust_scale': {'dist': 'normal', 'sigma': 0.02, 'truncate': 3},
        'epoch_window_s': {'dist': 'uniform', 'low': 0, 'high': 86400}},
    'requirements': {'propellant_total_g': {'max': '< 20'}}}


class TestReproducible(CampaignTest):
    def test_engines_and_worker_counts_give_the_same_table(self):
        spec_path = write_spec(self.tmp, SMALL, 'small.yaml')
        run(spec_path, 6, self.dir('w1'), workers=1)
        run(spec_path, 6, self.dir('w2'), workers=2)
        tmp = self.dir('dask_tmp')  # its TMPDIR: nothing may be left there
        os.makedirs(tmp)
        cli('run', '--spec', spec_path, '--runs', 6, '--out', self.dir('dask'), '--cluster',
            'local', '--workers', 2, '--no-report', '--quiet', env=dict(ENV, TMPDIR=tmp))
        self.assertEqual(os.listdir(tmp), [])
        self.assertEqual(os.listdir(self.dir('dask')), ['campaign.sqlite'])
        tables = [Store(self.dir(d)).table() for d in ('w1', 'w2', 'dask')]
        self.assertEqual(len(tables[0]), 6)
        self.assertTrue(all(r['status'] == 'OK' for r in tables[0].values()))
        self.assertIn('propellant_total_g', tables[0][1])
        self.assertEqual(tables[0], tables[1], 'embedded pool, 1 vs 2 workers')
        self.assertEqual(tables[0], tables[2], 'embedded pool vs Dask LocalCluster')
        store = Store(self.dir('dask'))
        self.assertIn('Dask', store.meta('last_session')['engine'])
        store.close()

    def test_rerun_reproduces_the_metrics_bit_for_bit(self):
        out = self.dir('rerun')
        run(write_spec(self.tmp, dict(SMALL, seed=6), 'rerun.yaml'), 3, out)
        p = cli('rerun', out, 2, '--out-every', 10)
        self.assertIn('identical bit for bit', p.stdout)
        csv = os.path.join(out, 'rerun', 'run_2.csv')
        with open(csv) as f:
            lines = f.readlines()
        self.assertTrue(lines[0].startswith('t,mode,'))
        self.assertGreater(len(lines), 25)
        self.assertEqual(cli('rerun', out, 9, check=False).returncode, 1)


class TestResume(CampaignTest):
    def test_killed_driver_resumes_to_the_clean_table(self):
        doc = dict(SMALL, mission={'duration_s': 1000})
        spec_path = write_spec(self.tmp, doc, 'resume.yaml')
        runs = 30
        clean, killed = self.dir('clean'), self.dir('killed')
        run(spec_path, runs, clean, workers=2)
        proc = subprocess.Popen([sys.executable, CLI, 'run', '--spec', spec_path, '--runs',
                                 str(runs), '--out', killed, '--workers', '1', '--no-report'],
                                env=ENV, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        stored = self._wait_for_rows(killed, 4, proc)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        stored = self._count(killed)
        self.assertLess(stored, runs, 'the driver finished before it could be killed')
        self.assertGreaterEqual(stored, 4)
        with self.assertRaises(Exception):  # the directory holds a campaign: --resume needed
            run(spec_path, runs, killed)
        p = cli('run', '--out', killed, '--runs', runs, '--resume', '--no-report')
        self.assertIn('%d runs to go' % (runs - stored), p.stderr)
        self.assertEqual(Store(killed).table(), Store(clean).table())

    def _count(self, out):
        path = os.path.join(out, 'campaign.sqlite')
        if not os.path.exists(path):
            return 0
        try:
            db = sqlite3.connect(path, timeout=1.0)
            n = db.execute('SELECT count(*) FROM runs').fetchone()[0]
            db.close()
            return n
        except sqlite3.OperationalError:  # table not created yet
            return 0

    def _wait_for_rows(self, out, n, proc):
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if self._count(out) >= n:
                return
            time.sleep(0.01)


class TestFailures(CampaignTest):
    """Wheel momentum beyond the limit makes adcs_sim refuse some runs; a requirement that no
    run meets is FAIL with the runs that break it."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        wheels = {'dist': 'uniform', 'low': -0.024, 'high': 0.024}  # limit 0.020
        doc = dict(SMALL, seed=3,
                   dispersions=dict(SMALL['dispersions'], initial_wheel_momentum_nms=wheels),
                   requirements={'propellant_total_g': {'max': '< 0.001', 'p50': '< 0.001',
                                                        'p90': '< 20'}})
        cls.out = os.path.join(cls.tmp, 'failures')
        cls.p = cli('run', '--spec', write_spec(cls.tmp, doc, 'fail.yaml'), '--runs', 8,
                    '--out', cls.out, '--workers', 2, '--check', check=False)
        store = Store(cls.out)
        cls.rows = store.rows()
        store.close()
        with open(os.path.join(cls.out, 'summary.json')) as f:
            cls.summary = json.load(f)
        with open(os.path.join(cls.out, 'report.md')) as f:
            cls.report = f.read()

    def test_refused_runs_are_failed_rows_with_their_error(self):
        self.assertEqual(self.p.returncode, 4, self.p.stderr)  # --check: a verdict not PASS
        self.assertEqual([r['run_id'] for r in self.rows], list(range(1, 9)))
        failed = [r for r in self.rows if r['status'] == 'FAILED']
        ok = [r for r in self.rows if r['status'] == 'OK']
        self.assertTrue(failed and ok, [r['status'] for r in self.rows])
        for r in failed:
            self.assertIn('initial_wheel_momentum_nms', r['error'])
            self.assertIn('max_momentum_nms', r['error'])
            h = [abs(r['in_initial_wheel_momentum_nms_%d' % i]) for i in range(1, 5)]
            self.assertGreater(max(h), 0.019)
        for r in ok:
            self.assertIsNotNone(r['propellant_total_g'])
        self.assertIn('| %d | run | adcs_sim exit status 1' % failed[0]['run_id'], self.report)

    def test_failing_requirement_is_reported_with_its_runs(self):
        verdicts = {v['requirement']: v for v in self.summary['requirements']}
        mx = verdicts['propellant_total_g max < 0.001']
        self.assertEqual(mx['verdict'], 'FAIL')
        self.assertEqual(sorted(mx['violating_run_ids']), list(range(1, 9)))
        p50 = verdicts['propellant_total_g p50 < 0.001']
        self.assertEqual(p50['verdict'], 'FAIL')  # demonstrably: no run meets it
        self.assertEqual(p50['runs_meeting'], 0)
        p90 = verdicts['propellant_total_g p90 < 20']  # met by every OK run
        self.assertEqual(p90['verdict'], 'FAIL')  # a FAILED run counts as violating
        self.assertEqual(p90['violating_run_ids'],
                         [r['run_id'] for r in self.rows if r['status'] == 'FAILED'])
        self.assertIn('**FAIL**', self.report)
        self.assertIn('`propellant_total_g max < 0.001` broken by runs', self.report)
        self.assertIn('adcs_campaign rerun %s' % self.out, self.report)
        self.assertTrue(os.path.exists(os.path.join(self.out, 'fig_propellant_total_g.png')))

    def test_timeout_is_a_failed_row_that_resume_runs_again(self):
        out = os.path.join(self.tmp, 'timeout')
        spec_path = write_spec(self.tmp, dict(SMALL, mission={'duration_s': 5000}), 'slow.yaml')
        run(spec_path, 2, out, run_timeout=0.02)
        rows = rows_of(out)
        self.assertEqual([(r['status'], r['failure']) for r in rows], [('FAILED', 'timeout')] * 2)
        self.assertIn('timed out', rows[0]['error'])
        run(spec_path, 2, out, run_timeout=300, resume=True)
        self.assertEqual([r['status'] for r in rows_of(out)], ['OK', 'OK'])

    def test_resume_keeps_the_mission_failures(self):
        p = cli('run', '--out', self.out, '--runs', 8, '--resume', '--no-report')
        self.assertIn('all 8 runs are stored; nothing to run', p.stderr)
        self.assertEqual(rows_of(self.out), self.rows)


class TestWorkerHost(CampaignTest):
    """What a worker host runs for the driver's adcs_sim path: the path, else $ADCS_SIM; a
    host that cannot run it, or runs another build, gives an engine failure."""

    def outcome(self, sim_path, env):
        spec = spec_mod.load(write_spec(self.tmp, SMALL, 'host.yaml'))
        inputs = spec.sample(1)
        task = runner.make_task(1, inputs.seed, runner.overrides_yaml(inputs), spec.mission,
                                sim_path, 60.0, scratch=self.dir('host'))
        with unittest.mock.patch.dict(os.environ, env):
            raw = runner.execute(task, spec.base.files)
        row, _ = runner.evaluate(raw, inputs, spec.base, spec.required_metrics(),
                                 runner.file_sha256(paths.find_adcs_sim()))
        return row

    def test_adcs_sim_on_the_worker_host(self):
        missing, sim = os.path.join(self.tmp, 'elsewhere', 'adcs_sim'), paths.find_adcs_sim()
        row = self.outcome(missing, {'ADCS_SIM': ''})
        self.assertEqual((row['status'], row['failure']), ('FAILED', 'engine'))
        self.assertIn('cannot run %s' % missing, row['error'])
        self.assertEqual(self.outcome(missing, {'ADCS_SIM': sim})['status'], 'OK')
        row = self.outcome(missing, {'ADCS_SIM': '/bin/true'})
        self.assertEqual(row['failure'], 'engine')
        self.assertIn('ran a different adcs_sim build', row['error'])


def rows_of(out):
    store = Store(out)
    try:
        return store.rows()
    finally:
        store.close()


DASK_SCHEDULER = os.path.join(paths.SOURCE_ROOT, 'scripts', 'adcs_dask_scheduler')
DASK_WORKER = os.path.join(paths.SOURCE_ROOT, 'scripts', 'adcs_dask_worker')
# Runs of ~0.5-2 s wall: long enough to kill a worker while it runs one.
DASK_SPEC = dict(SMALL, mission={'duration_s': 3000},
                 requirements={'detumble_time_s': {'max': '< 100000'}})


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def wait_for(condition, what, timeout=180.0, proc=None):
    """Poll condition() until it is true; fails naming `what` (or when proc ends first)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        if proc is not None and proc.poll() is not None:
            raise AssertionError('%s: the campaign ended first (exit %d)' % (what,
                                                                          proc.returncode))
        time.sleep(0.05)
    raise AssertionError('%s: not within %.0f s' % (what, timeout))


def descendants(proc):
    try:
        return psutil.Process(proc.pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def running_sims(proc):
    return [q for q in descendants(proc) if q.name() == 'adcs_sim']


class DaskCluster(object):
    """A scheduler and workers started the README's way, each in a plain environment (PATH,
    HOME) with TMPDIR = DIR/tmp, and campaigns driven from the same environment."""

    def __init__(self, directory):
        self.dir, self.tmp = directory, os.path.join(directory, 'tmp')
        os.makedirs(self.tmp)
        self.env = {'PATH': '/usr/bin:/bin', 'HOME': os.environ.get('HOME', '/root'),
                    'LANG': 'C.UTF-8', 'TMPDIR': self.tmp}
        port = free_port()
        self.address = 'tcp://127.0.0.1:%d' % port
        self.procs = []
        self.scheduler = self.start('scheduler', [DASK_SCHEDULER, '--host', '127.0.0.1',
                                                  '--port', str(port)])

    def start(self, name, cmd, env=None):
        with open(os.path.join(self.dir, name + '.log'), 'w') as log:
            p = subprocess.Popen(cmd, env=env or self.env, cwd=self.dir,
                                 stdin=subprocess.DEVNULL, stdout=log,
                                 stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(p)
        return p

    def workers(self, *names):
        """adcs_dask_workers, once registered with the scheduler."""
        procs = [self.start(n, [DASK_WORKER, self.address, '--nworkers', '1', '--nthreads',
                                '1']) for n in names]
        for n in names:
            wait_for(lambda: self.registered(n), '%s registered' % n)
        return procs

    def registered(self, name):
        with open(os.path.join(self.dir, name + '.log')) as f:
            return 'Registered to:' in f.read()

    def campaign(self, *args):
        """The driver, running (stderr piped)."""
        return subprocess.Popen([CLI, 'run'] + [str(a) for a in args] + [
            '--scheduler', self.address, '--run-timeout', '300', '--quiet'], env=self.env,
            cwd=self.dir, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, universal_newlines=True)

    def kill_worker(self, wrapper):
        """SIGKILL to the process group of the wrapper's dask worker (nanny and worker)."""
        os.killpg(psutil.Process(wrapper.pid).children()[0].pid, signal.SIGKILL)
        return wrapper.wait(timeout=60)

    def stop(self, proc):
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
        try:
            return proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            return proc.wait()

    def close(self):
        for p in reversed(self.procs):
            self.stop(p)

    def listeners(self):
        """(process name, ip, port) of every listening socket of the cluster's processes."""
        out = []
        for p in self.procs:
            if p.poll() is None:
                for q in [psutil.Process(p.pid)] + descendants(p):
                    out += [(q.name(), c.laddr.ip, c.laddr.port) for c in q.connections('inet')
                            if c.status == psutil.CONN_LISTEN]
        return out


def finish(proc, timeout=300):
    _, err = proc.communicate(timeout=timeout)
    return proc.returncode, err


class TestDaskCluster(CampaignTest):
    """A worker that cannot import adcs_campaign (Debian's dask-worker from a plain shell):
    exit 3 with the reason, 4 runs FAILED of kind engine; then `--resume` to 12 runs on two
    adcs_dask_worker workers, one killed (SIGKILL) while it runs adcs_sim."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.cluster = c = DaskCluster(os.path.join(cls.tmp, 'cluster'))
        cls.out = os.path.join(c.dir, 'campaign')
        spec_path = write_spec(c.dir, DASK_SPEC, 'dask.yaml')
        try:
            broken = c.start('plain_worker', ['/usr/bin/dask-worker', c.address, '--nthreads',
                                              '1', '--host', '127.0.0.1', '--no-dashboard',
                                              '--local-directory', os.path.join(c.dir, 'plain')],
                             env=dict(c.env, TMPDIR=c.dir))
            cls.broken = finish(c.campaign('--spec', spec_path, '--runs', 4, '--out', cls.out))
            cls.broken_rows = rows_of(cls.out)
            with open(os.path.join(cls.out, 'summary.json')) as f:
                cls.broken_summary = json.load(f)
            c.stop(broken)
            workers = c.workers('worker_a', 'worker_b')
            cls.resumed = c.campaign('--out', cls.out, '--runs', 12, '--resume', '--no-report')
            sims = wait_for(lambda: all(running_sims(w) for w in workers) and running_sims(
                workers[1]), 'both workers running adcs_sim', proc=cls.resumed)
            cls.listeners = c.listeners()
            cmd = running_sims(workers[1])[0].cmdline()
            cls.killed_seed = int(cmd[cmd.index('--seed') + 1])  # the run it was running
            cls.killed_status = c.kill_worker(workers[1])
            cls.resumed_result = finish(cls.resumed)
            cls.orphans = [q.pid for q in sims if q.is_running() and q.status() != 'zombie']
            run(spec_path, 12, os.path.join(cls.tmp, 'pool'), workers=2, run_timeout=300)
        finally:
            c.close()

    def test_an_import_failure_is_an_engine_failure_not_a_verdict(self):
        status, err = self.broken
        self.assertEqual(status, 3, err)
        self.assertIn('4 of 4 runs did not run: engine failure', err)
        self.assertIn("No module named 'adcs_campaign'", err)
        self.assertIn('scripts/adcs_dask_worker', err)
        self.assertNotIn('violate', err)
        self.assertEqual([(r['status'], r['failure']) for r in self.broken_rows],
                         [('FAILED', 'engine')] * 4)
        verdict, = self.broken_summary['requirements']
        self.assertEqual((verdict['runs'], verdict['runs_violating'], verdict['verdict']),
                         (0, 0, 'INSUFFICIENT RUNS'))
        self.assertEqual(self.broken_summary['runs_not_run'], 4)

    def test_resume_with_a_worker_killed_mid_run_gives_the_local_pool_table(self):
        status, err = self.resumed_result
        self.assertEqual(status, 0, err)
        self.assertIn('running again 4 FAILED runs: 4 did not run (engine failure)', err)
        self.assertIn('12 runs to go of 12', err)
        self.assertEqual(self.killed_status, 128 + signal.SIGKILL)
        self.assertEqual(self.orphans, [], 'adcs_sim of the killed worker still running')
        table, pool = Store(self.out).table(), Store(self.dir('pool')).table()
        self.assertEqual(sorted(table), list(range(1, 13)))
        self.assertTrue(all(r['status'] == 'OK' for r in table.values()))
        self.assertEqual(table, pool, 'Dask cluster with a worker killed vs local pool')
        killed_run = [i for i, r in table.items() if r['seed'] == self.killed_seed]
        self.assertEqual(len(killed_run), 1, 'the run the killed worker was running')

    def test_every_listener_is_on_the_host_given(self):
        names = [n for n, _, _ in self.listeners]
        self.assertGreaterEqual(len(self.listeners), 8, self.listeners)  # 2 + 2 x 3
        self.assertGreaterEqual(names.count('dask'), 2, self.listeners)  # scheduler, nannies
        self.assertEqual([l for l in self.listeners if l[1] != '127.0.0.1'], [])

    def test_no_temporary_files_are_left(self):
        self.assertEqual(os.listdir(self.cluster.tmp), [])
        self.assertFalse(os.path.exists(os.path.join(self.out, '.scratch')))


class TestDaskEngineLost(CampaignTest):
    """The only worker killed for good: after --engine-wait the rest are engine failures;
    then the scheduler killed during `--resume`: the same, with its reason."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.cluster = c = DaskCluster(os.path.join(cls.tmp, 'lost'))
        cls.out = os.path.join(c.dir, 'campaign')
        spec_path = write_spec(c.dir, DASK_SPEC, 'dask.yaml')
        try:
            worker, = c.workers('worker')
            driver = c.campaign('--spec', spec_path, '--runs', 8, '--out', cls.out,
                                '--engine-wait', 5, '--no-report')
            wait_for(lambda: count_rows(cls.out) >= 1, 'a first run', proc=driver)
            c.kill_worker(worker)
            cls.no_worker = finish(driver)
            cls.no_worker_rows = rows_of(cls.out)
            c.workers('worker_2')
            driver = c.campaign('--out', cls.out, '--runs', 8, '--resume', '--engine-wait', 5,
                                '--no-report')
            ok = sum(r['status'] == 'OK' for r in cls.no_worker_rows)
            wait_for(lambda: count_ok(cls.out) > ok, 'a resumed run', proc=driver)
            os.killpg(c.scheduler.pid, signal.SIGKILL)
            cls.no_scheduler = finish(driver)
            cls.no_scheduler_rows = rows_of(cls.out)
        finally:
            c.close()

    def test_a_worker_lost_for_good(self):
        status, err = self.no_worker
        self.assertEqual(status, 3, err)
        self.assertIn('no worker connected to the scheduler %s for 5 s' % self.cluster.address,
                      err)
        kinds = [r['failure'] for r in self.no_worker_rows]
        self.assertEqual(len(kinds), 8)
        self.assertIn(None, kinds)
        self.assertEqual(set(kinds), {None, 'engine'})

    def test_the_scheduler_gone(self):
        status, err = self.no_scheduler
        self.assertEqual(status, 3, err)
        self.assertIn('connection to the scheduler %s was lost' % self.cluster.address, err)
        self.assertNotIn('violate', err)
        self.assertGreater(sum(r['status'] == 'OK' for r in self.no_scheduler_rows),
                           sum(r['status'] == 'OK' for r in self.no_worker_rows))
        self.assertEqual(os.listdir(self.cluster.tmp), [])


def count_rows(out, where=''):
    if not os.path.exists(os.path.join(out, 'campaign.sqlite')):
        return 0
    try:
        db = sqlite3.connect(os.path.join(out, 'campaign.sqlite'), timeout=1.0)
        try:
            return db.execute('SELECT count(*) FROM runs ' + where).fetchone()[0]
        finally:
            db.close()
    except sqlite3.OperationalError:  # not created yet
        return 0


def count_ok(out):
    return count_rows(out, "WHERE status = 'OK'")


if __name__ == '__main__':
    unittest.main()
