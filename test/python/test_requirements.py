"""Requirement verdicts of adcs_campaign on synthetic runs (no adcs_sim): the population
confidence of percentile requirements (one-sided Clopper-Pearson), INSUFFICIENT RUNS, FAILED
runs counted as violating, sample statements, and the metric aliases."""

import math
import unittest

from scipy import stats

from adcs_campaign import requirements as R
from adcs_campaign.errors import SpecError

X = 'propellant_total_g'  # any one-number-per-run metric


def rows(values, failed=()):
    out = []
    for i, v in enumerate(values, start=1):
        out.append({'run_id': i, 'status': 'FAILED' if i in failed else 'OK', X: v,
                    'detumble_time_s': v})
    return out


def req(stat, bound, metric='detumble_time_s', confidence=0.9):
    return R.parse({metric: {stat: bound, 'confidence': confidence}}, 0.9)[0]


class TestPercentileVerdicts(unittest.TestCase):
    def test_zero_failures_needs_enough_runs(self):
        # p90 < 3000 at 90 %: n runs without a violation give confidence 1 - 0.9^n,
        # which reaches 0.9 at n = 22 (0.9^22 = 0.0985) but not at 21 (0.9^21 = 0.109).
        r = req('p90', '< 3000')
        self.assertEqual(R.runs_needed(0.9, 0.9), 22)
        v21 = R.evaluate(r, rows([2500.0] * 21))
        self.assertEqual(v21['verdict'], 'INSUFFICIENT RUNS')
        self.assertAlmostEqual(v21['confidence_population_meets'], 1 - 0.9 ** 21, places=12)
        v22 = R.evaluate(r, rows([2500.0] * 22))
        self.assertEqual(v22['verdict'], 'PASS')
        self.assertAlmostEqual(v22['confidence_population_meets'], 1 - 0.9 ** 22, places=12)
        # the lower bound on the meeting fraction at 90 % is 0.1^(1/n) with no violation
        self.assertAlmostEqual(v22['meeting_fraction_lower_bound'], 0.1 ** (1 / 22.0), places=9)

    def test_p99_with_20_runs_is_insufficient(self):
        v = R.evaluate(req('p99', '< 3000'), rows([2500.0] * 20))
        self.assertEqual(v['verdict'], 'INSUFFICIENT RUNS')
        self.assertEqual(v['runs_needed_without_violation'],
                         math.ceil(math.log(0.1) / math.log(0.99)))  # 230

    def test_confidence_with_violations_is_the_binomial_tail(self):
        # 100 runs, 3 violating p95 < X: confidence = P(Binom(100, 0.95) <= 96)
        values = [1.0] * 97 + [5.0] * 3
        v = R.evaluate(req('p95', '< 2', X, 0.9), rows(values))
        self.assertAlmostEqual(v['confidence_population_meets'],
                               stats.binom.cdf(96, 100, 0.95), places=12)
        self.assertEqual(v['verdict'], 'FAIL')  # ~74 % < 90 %: not demonstrated
        self.assertEqual(v['violating_run_ids'], [98, 99, 100])
        lo, _ = R.clopper_pearson(97, 100, 0.9)
        self.assertAlmostEqual(lo, stats.beta.ppf(0.1, 97, 4), places=12)
        self.assertLess(lo, 0.95)
        v = R.evaluate(req('p95', '< 2', X, 0.5), rows(values))
        self.assertEqual(v['verdict'], 'PASS')  # at 50 % confidence 74 % suffices

    def test_demonstrated_failure_with_few_runs(self):
        v = R.evaluate(req('p50', '< 1', X), rows([2.0] * 6))
        self.assertEqual(v['verdict'], 'FAIL')
        self.assertLess(v['meeting_fraction_upper_bound'], 0.5)

    def test_failed_runs_and_never_count_as_violating(self):
        values = [2500.0] * 28 + [-1.0, 2500.0]  # run 29 never detumbled (-1)
        v = R.evaluate(req('p90', '< 3000'), rows(values, failed={30}))
        self.assertEqual(v['runs_violating'], 2)
        self.assertEqual(sorted(v['violating_run_ids']), [29, 30])
        self.assertEqual(v['sample_value'], 2500.0)

    def test_greater_than_uses_the_other_tail(self):
        # p5 > 0.9: 95 % of the population must be above 0.9
        r = req('p5', '> 0.9', X)
        self.assertAlmostEqual(r.needed_fraction(), 0.95)
        v = R.evaluate(r, rows([0.95] * 45))
        self.assertEqual(v['verdict'], 'PASS')  # 1 - 0.95^45 = 0.90
        self.assertGreaterEqual(v['confidence_population_meets'], 0.9)


class TestSampleStatements(unittest.TestCase):
    def test_max_min_mean(self):
        v = R.evaluate(req('max', '< 15', X), rows([1.0, 16.0, 3.0, 20.0]))
        self.assertEqual((v['verdict'], v['sample_value'], v['violating_run_ids']),
                         ('FAIL', 20.0, [4, 2]))
        self.assertEqual(R.evaluate(req('max', '< 15', X), rows([1.0, 2.0]))['verdict'],
                         'PASS')
        self.assertEqual(R.evaluate(req('min', '>= 1', X), rows([1.0, 2.0]))['verdict'],
                         'PASS')
        v = R.evaluate(req('mean', '< 2', X), rows([1.0, 2.0]))
        self.assertEqual((v['verdict'], v['sample_value']), ('PASS', 1.5))
        v = R.evaluate(req('max', '< 15', X), rows([1.0, 2.0], failed={2}))
        self.assertEqual(v['verdict'], 'FAIL')  # a FAILED run has no value


class TestParsing(unittest.TestCase):
    def test_aliases(self):
        r = R.parse({'sun_pointing_error_steady_deg': {'p95_of_p95': '< 0.2'}}, 0.9)[0]
        self.assertEqual(r.metric, 'SUN_POINTING_steady_error_p95_deg')
        self.assertEqual((r.statistic, r.q, r.op, r.threshold), ('quantile', 0.95, '<', 0.2))
        r = R.parse({'earth_pointing_error_deg': {'max_of_max': '< 120'}}, 0.9)[0]
        self.assertEqual(r.metric, 'EARTH_POINTING_error_max_deg')
        r = R.parse({'SUN_POINTING_time_s': {'min': '> 1000'}}, 0.9)[0]
        self.assertEqual(r.metric, 'SUN_POINTING_time_s')
        self.assertEqual(R.parse({}, 0.9), [])

    def test_errors(self):
        for raw, key in [({'detumble_time_s': {'p0': '< 1'}}, 'requirements.detumble_time_s.p0'),
                         ({'detumble_time_s': {'p99_of_p95': '< 1'}},
                          'requirements.detumble_time_s.p99_of_p95'),
                         ({'detumble_time_s': {'max': '== 1'}}, 'requirements.detumble_time_s.max'),
                         ({'detumble_time_s': {'max': 3}}, 'requirements.detumble_time_s.max'),
                         ({'detumble_time_s': 'p99 < 3'}, 'requirements.detumble_time_s')]:
            with self.assertRaises(SpecError) as ctx:
                R.parse(raw, 0.9)
            self.assertTrue(str(ctx.exception).startswith(key + ':'), str(ctx.exception))


if __name__ == '__main__':
    unittest.main()
