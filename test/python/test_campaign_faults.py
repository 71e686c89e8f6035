"""The fault campaign and the flight-review requirements of the shipped specs.

  - faults: validation names the key; one fault per run, a pure function of the seed and the
    run id, every kind drawn; the outcome of a run (detected, isolated, latency, restored,
    latent faults counted from their detection) on synthetic summaries;
  - requirements METRIC@KIND apply to the runs of that fault kind only;
  - the shipped specs with the real adcs_sim and dispersed truth: a small default campaign
    (24 runs) passes every requirement or is short of runs only, with no false alarm; a
    small fault campaign (36 runs, every kind) detects and isolates every stuck-open jet and
    failed wheel (also with a gyro bias step) within its bound, isolates nothing that was
    not injected, and restores the pointing within an orbit.
"""

import os
import shutil
import tempfile
import unittest

import adcs_names as names
from adcs_campaign import campaign, faults, paths, report
from adcs_campaign import requirements as req_mod
from adcs_campaign.errors import SpecError

SPECS = os.path.join(paths.SOURCE_ROOT, 'config', 'campaigns')
GOOD = ('PASS', 'INSUFFICIENT RUNS')


class TestFaultSpec(unittest.TestCase):
    def spec(self, **kw):
        raw = {'start_s': {'low': 3000, 'high': 7500}}
        raw.update(kw)
        return faults.FaultSpec(raw)

    def test_bad_entries_name_the_key(self):
        for raw, key in (({'kinds': ['jet_stuck_sideways']}, 'faults.kinds'),
                         ({'start_s': {'low': 10, 'high': 5}}, 'faults.start_s'),
                         ({'blackout_duration_s': -1}, 'faults.blackout_duration_s'),
                         ({'start': 3}, 'faults.start')):
            with self.assertRaises(SpecError) as e:
                self.spec(**raw)
            self.assertIn(key, str(e.exception))

    def test_one_fault_per_run_from_the_seed_and_every_kind(self):
        s = self.spec()
        draws = [s.draw(7, i) for i in range(1, 121)]
        self.assertEqual([d.specs() for d in draws], [s.draw(7, i).specs() for i in range(1, 121)])
        self.assertEqual(set(d.kind for d in draws), set(faults.KINDS))
        for d in draws:
            self.assertTrue(3000 <= d.start_s <= 7500)
            self.assertEqual(d.unit == 0, d.kind not in faults.WITH_UNIT)
        both = next(d for d in draws if d.kind == 'wheel_failed+gyro_bias_step')
        self.assertEqual(len(both.specs()), 2)
        self.assertTrue(both.specs()[0].startswith('wheel_failed unit=%d start=' % both.unit))
        self.assertIn('bias_deg_s=', both.specs()[1])

    def test_outcome(self):
        row = {'in_fault_kind': 'jet_stuck_on', 'in_fault_unit': 2, 'in_fault_start_s': 3000.0,
               'first_safe_entry_s': 3001.1, 'pointing_restored_after_fault_s': 40.0,
               'duration_s': 13200.0}
        o = faults.outcome(row, [{'t_s': 3001.5, 'kind': 'jet_stuck_on', 'unit': 2}], 5677.0)
        self.assertEqual(o['fault_detected'], 1.0)
        self.assertAlmostEqual(o['fault_latency_s'], 1.1)
        self.assertEqual(o['fault_isolated'], 1.0)
        self.assertEqual(o['fault_wrong_isolations'], 0.0)
        self.assertEqual(o['fault_restored_within_orbit'], 1.0)
        # The look-alike isolated instead: wrong, not isolated.
        o = faults.outcome(row, [{'t_s': 3001.5, 'kind': 'jet_stuck_off', 'unit': 4}], 5677.0)
        self.assertEqual((o['fault_isolated'], o['fault_wrong_isolations']), (0.0, 1.0))
        # A latent stuck-closed jet found 7000 s later: its orbit counts from the detection.
        latent = dict(row, in_fault_kind='jet_stuck_off', first_safe_entry_s=None,
                      pointing_restored_after_fault_s=7030.0, duration_s=17000.0)
        o = faults.outcome(latent, [{'t_s': 10000.0, 'kind': 'jet_stuck_off', 'unit': 2}],
                           5677.0)
        self.assertEqual((o['fault_latency_s'], o['fault_restored_within_orbit']), (7000.0, 1.0))
        # Ends before an orbit has passed: not counted either way.
        o = faults.outcome(dict(latent, duration_s=12000.0),
                           [{'t_s': 10000.0, 'kind': 'jet_stuck_off', 'unit': 2}], 5677.0)
        self.assertIsNone(o['fault_restored_within_orbit'])
        # Nothing to isolate for a blackout; found by the estimator's fall-back.
        o = faults.outcome(dict(row, in_fault_kind='star_tracker_blackout', in_fault_unit=0,
                                first_safe_entry_s=None, gyro_propagation_after_fault_s=3000.0),
                           [], 5677.0)
        self.assertEqual((o['fault_detected'], o['fault_latency_s'], o['fault_isolated']),
                         (1.0, 0.0, None))
        self.assertEqual(faults.outcome({}, [], 5677.0), {})

    def test_requirements_of_one_fault_kind(self):
        (r,) = req_mod.parse({'fault_latency_s@jet_stuck_on': {'max': '< 2'}}, 0.9)
        rows = [{'run_id': 1, 'status': 'OK', 'in_fault_kind': 'jet_stuck_on',
                 'fault_latency_s': 1.2},
                {'run_id': 2, 'status': 'OK', 'in_fault_kind': 'wheel_failed',
                 'fault_latency_s': 9.0}]
        v = req_mod.evaluate(r, rows)
        self.assertEqual((v['verdict'], v['runs']), ('PASS', 1))
        with self.assertRaises(SpecError) as e:
            req_mod.parse({'fault_latency_s@jet_wobbles': {'max': '< 2'}}, 0.9)
        self.assertIn('requirements.fault_latency_s@jet_wobbles', str(e.exception))


class TestShippedSpecs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='test_campaign_faults_')

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_spec(self, name, runs):
        out = os.path.join(self.tmp, name)
        campaign.run_campaign(os.path.join(SPECS, name + '.yaml'), runs, out, workers=2,
                              report=False, quiet=True, log=lambda m: None)
        return report.write_report(out, log=lambda m: None, figures=False)

    def test_default_campaign_passes_or_is_short_of_runs(self):
        s = self.run_spec('default', 24)
        self.assertEqual(s['runs_ok'], 24, s['failed_runs'])
        for v in s['requirements']:
            self.assertIn(v['verdict'], GOOD, v)
        metrics = set(v['metric'] for v in s['requirements'])
        for m in ('rate_after_fine_deg_s', 'propellant_detumble_g', 'safe_entries',
                  'peak_wheel_momentum_fraction', 'DETUMBLE_FINE_time_s'):
            self.assertIn(m, metrics)
        self.assertEqual(s['false_alarms']['alarms'], 0)
        self.assertEqual(s['ended_unpointed'], [])

    def test_fault_campaign_detects_isolates_and_recovers(self):
        s = self.run_spec('faults', 36)
        self.assertEqual(s['runs_ok'], 36, s['failed_runs'])
        for v in s['requirements']:
            self.assertIn(v['verdict'], GOOD, v)
        table = dict((f['kind'], f) for f in s['faults'])
        self.assertEqual(set(table), set(faults.KINDS))
        for kind, bound in (('jet_stuck_on', 2.0), ('wheel_failed', 5.0),
                            ('wheel_failed+gyro_bias_step', 5.0)):
            f = table[kind]
            self.assertEqual((f['detection_rate'], f['isolation_rate']), (1.0, 1.0), f)
            self.assertLess(f['latency_max_s'], bound, f)
            self.assertEqual(f['restored_rate'], 1.0, f)
        self.assertEqual(sum(f['wrong_isolations'] for f in s['faults']), 0)
        # SAFE only where a jet fault was found; each SAFE run is named with its reason.
        for e in s['ended_unpointed']:
            self.assertEqual(e['final_mode'], names.MODES[names.mode.SAFE], e)
            self.assertIn('actuator fault', e['reason'])


if __name__ == '__main__':
    unittest.main()
