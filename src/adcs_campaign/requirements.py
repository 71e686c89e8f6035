"""Requirements on the campaign's metrics and their verdicts.

Spec form: `requirements: {METRIC: {STATISTIC: "OP VALUE", confidence: C}}` with OP one of
< <= > >= and STATISTIC
  max, min, mean  sample statements over the runs (every run must have a value)
  pNN             the population's NN-th percentile (0 < NN < 100), e.g. p99: "< 3000"
  pNN_of_S        for the per-mode error aliases below: the NN-th percentile over runs of
                  each run's statistic S (mean, p95, max); max_of_S, min_of_S, mean_of_S too
METRIC is a metric of adcs_sim's --summary-json (e.g. detumble_time_s, SUN_POINTING_time_s,
propellant_per_orbit_g), the derived peak_wheel_momentum_fraction (peak wheel momentum / the
run's own h_max), or an alias <mode>_error_steady_deg / <mode>_error_deg (mode in lower
case) / pointing_error_deg / estimation_error_deg; sun_pointing_error_steady_deg with p95_of_p95
is the 95th percentile over runs of SUN_POINTING_steady_error_p95_deg. METRIC@KIND (KIND an
injected fault kind of faults.py, e.g. fault_latency_s@jet_stuck_on) is the requirement over
the runs that injected that fault only.

Percentile verdicts are statements about the population, not the sample. For "pNN < X" a
run meets it when its value is < X; the population meets it when more than q = NN/100 of
it does. With s of n runs meeting (a run without the metric - crashed, timed out, or never
produced it - counts as not meeting), the confidence
that the population meets it is the one-sided Clopper-Pearson level
    conf = P(Binomial(n, q) <= s - 1)
(equivalently, the lower bound on the meeting fraction at that confidence equals q).
PASS when conf >= the configured confidence c; FAIL when the upper Clopper-Pearson bound
at c is below q (the population demonstrably misses it) or n is large enough and conf < c;
INSUFFICIENT RUNS when n < ceil(ln(1 - c) / ln q), i.e. even n runs with no violation could
not reach c. For "pNN > X" the meeting fraction needed is 1 - q.
"""

import math
import operator
import re

import numpy as np

import adcs_names as names

from .errors import SpecError
from .faults import KINDS as FAULT_KINDS

MODES = names.MODES  # in number order (names.yaml modes, msg/ModeStatus.msg MODE_*)
POINTED_MODES = tuple(names.MODES[m] for m in (names.mode.SLEW, names.mode.SUN_POINTING,
                                               names.mode.EARTH_POINTING, names.mode.DESATURATION))
RUN_STATS = ('mean', 'p95', 'max')
FIXED_METRICS = (
    'duration_s', 'orbit_period_s', 'detumble_time_s', 'rate_after_fine_deg_s',
    'pointing_error_mean_deg', 'pointing_error_p95_deg', 'pointing_error_max_deg',
    'propellant_total_g', 'propellant_detumble_g', 'propellant_per_orbit_g',
    'peak_wheel_momentum_nms', 'peak_wheel_momentum_after_first_day_nms',
    'star_tracker_availability', 'estimation_error_mean_deg', 'estimation_error_p95_deg',
    'estimation_error_max_deg', 'H_N_start_nms', 'H_N_end_nms', 'desaturations',
    'transitions', 'safe_entries', 'first_safe_entry_s', 'fault_declaration_count',
    'fault_start_s', 'gyro_propagation_after_fault_s', 'pointing_restored_after_fault_s',
    'propellant_after_fault_g')
# peak wheel momentum / the run's own h_max; the fault outcome of faults.outcome (1 / 0 for
# yes / no, latency in s): detected, latency, correctly isolated, wrong isolations, pointing
# restored within one orbit.
DERIVED_METRICS = ('peak_wheel_momentum_fraction', 'fault_detected', 'fault_latency_s',
                   'fault_isolated', 'fault_wrong_isolations', 'fault_restored_within_orbit')
NEVER_SENTINEL = ('detumble_time_s', 'rate_after_fine_deg_s')  # -1: never reached
OPS = {'<': operator.lt, '<=': operator.le, '>': operator.gt, '>=': operator.ge}
DEFAULT_CONFIDENCE = 0.9


def known_metric(name):
    if name in FIXED_METRICS or name in DERIVED_METRICS:
        return True
    m = re.match(r'^(%s)_(time_s|(steady_)?error_(mean|p95|max)_deg)$' % '|'.join(MODES), name)
    return bool(m)


def alias_metric(name, run_stat):
    """The per-run metric of an alias for run statistic run_stat, or None if not an alias."""
    m = re.match(r'^(%s)_error(_steady)?_deg$' % '|'.join(x.lower() for x in MODES), name)
    if m:
        mode = m.group(1).upper()
        return '%s_%serror_%s_deg' % (mode, 'steady_' if m.group(2) else '', run_stat)
    if name in ('pointing_error_deg', 'estimation_error_deg'):
        return name.replace('_deg', '_%s_deg' % run_stat)
    return None


def _parse_stat(key, text):
    """('max'|'min'|'mean'|'quantile', q, run_stat or None) from e.g. 'p95_of_p95'."""
    m = re.match(r'^(max|min|mean|p(\d+(?:\.\d+)?))(?:_of_(\w+))?$', text)
    if not m:
        raise SpecError(key, 'unknown statistic; use max, min, mean, pNN or pNN_of_S')
    run_stat = m.group(3)
    if run_stat is not None and run_stat not in RUN_STATS:
        raise SpecError(key, 'the per-run statistic after _of_ must be one of %s, got %r'
                        % (', '.join(RUN_STATS), run_stat))
    if m.group(2) is None:
        return m.group(1), None, run_stat
    q = float(m.group(2)) / 100.0
    if not 0.0 < q < 1.0:
        raise SpecError(key, 'the percentile must be strictly between 0 and 100, got %s'
                        % m.group(2))
    return 'quantile', q, run_stat


def _parse_bound(key, text):
    if not isinstance(text, str):
        raise SpecError(key, 'must be a string "OP VALUE" (OP one of < <= > >=), got %r'
                        % (text,))
    m = re.match(r'^\s*(<=|>=|<|>)\s*([-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?)\s*$', text)
    if not m:
        raise SpecError(key, 'must be "OP VALUE" with OP one of < <= > >=, got %r' % text)
    return m.group(1), float(m.group(2))


def _confidence(key, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value < 1:
        raise SpecError(key, 'must be a probability strictly between 0 and 1, got %r'
                        % (value,))
    return float(value)


class Requirement(object):
    def __init__(self, name, stat_key, bound, confidence):
        key = 'requirements.%s.%s' % (name, stat_key)
        full_name = name
        name, _, self.fault_kind = name.partition('@')
        if self.fault_kind and self.fault_kind not in FAULT_KINDS:
            raise SpecError('requirements.' + full_name, 'unknown fault kind %r after @ '
                            '(known: %s)' % (self.fault_kind, ', '.join(FAULT_KINDS)))
        self.fault_kind = self.fault_kind or None
        self.name, self.stat_key = full_name, stat_key
        self.statistic, self.q, run_stat = _parse_stat(key, stat_key)
        alias = alias_metric(name, run_stat or 'p95')
        if alias is not None:
            if run_stat is None:
                raise SpecError(key, '%s is a per-run distribution; say which statistic of '
                                'each run, e.g. %s_of_p95' % (name, stat_key))
            self.metric = alias_metric(name, run_stat)
        elif run_stat is not None:
            raise SpecError(key, '_of_%s applies only to the error aliases (e.g. '
                            'sun_pointing_error_steady_deg); %s is one number per run'
                            % (run_stat, name))
        elif not known_metric(name):
            raise SpecError('requirements.' + name, 'unknown metric (adcs_sim --summary-json '
                            'keys, peak_wheel_momentum_fraction, or an error alias)')
        else:
            self.metric = name
        self.op, self.threshold = _parse_bound(key, bound)
        self.confidence = confidence
        self.text = '%s %s %s %s' % (full_name, stat_key, self.op, '%g' % self.threshold)

    def meets(self, values):
        return OPS[self.op](values, self.threshold)

    def needed_fraction(self):
        """Fraction of the population that must meet the bound (percentile statements)."""
        return self.q if self.op in ('<', '<=') else 1.0 - self.q

    def to_dict(self):
        return {'name': self.name, 'statistic': self.stat_key, 'metric': self.metric,
                'op': self.op, 'threshold': self.threshold, 'confidence': self.confidence}


def parse(raw, default_confidence):
    """[Requirement] from the spec's requirements map."""
    if raw is None:
        return []
    if not isinstance(raw, dict):
        raise SpecError('requirements', 'must be a map of metric: {statistic: "OP VALUE"}')
    out = []
    for name, entry in raw.items():
        key = 'requirements.%s' % name
        if not isinstance(entry, dict) or not entry:
            raise SpecError(key, 'must be a map such as {p99: "< 3000"}, got %r' % (entry,))
        conf = default_confidence
        if 'confidence' in entry:
            conf = _confidence(key + '.confidence', entry['confidence'])
        for stat_key, bound in entry.items():
            if stat_key != 'confidence':
                out.append(Requirement(str(name), str(stat_key), bound, conf))
    return out


# -- evaluation --

def has_metrics(row):
    """OK, or FAILED only for a missing required metric (its other metrics are sound)."""
    return row['status'] == 'OK' or row.get('failure') == 'metrics'


def metric_values(rows, metric):
    """float array of the metric over rows (dicts); None/missing -> nan, never -> inf."""
    out = []
    for r in rows:
        v = r.get(metric)
        v = float('nan') if v is None else float(v)
        if metric in NEVER_SENTINEL and v == -1.0:
            v = float('inf')
        out.append(v)
    return np.asarray(out, dtype=float)


def clopper_pearson(s, n, c):
    """One-sided (lower, upper) bounds on a binomial fraction at confidence c."""
    from scipy import stats  # here: the driver of a campaign does not need it
    lower = 0.0 if s == 0 else float(stats.beta.ppf(1.0 - c, s, n - s + 1))
    upper = 1.0 if s == n else float(stats.beta.ppf(c, s + 1, n - s))
    return lower, upper


def runs_needed(f, c):
    """Smallest n whose n runs without a violation demonstrate fraction > f at confidence c."""
    return int(math.ceil(math.log(1.0 - c) / math.log(f) - 1e-12))


def evaluate(req, rows):
    """The verdict of one requirement over every run (dicts with run_id, status, metrics), or
    over the runs that injected its fault kind."""
    if req.fault_kind is not None:
        rows = [r for r in rows if r.get('in_fault_kind') == req.fault_kind]
    ids = [r['run_id'] for r in rows]
    ok = np.array([has_metrics(r) for r in rows], dtype=bool)
    v = metric_values(rows, req.metric)
    worst = float('inf') if req.op in ('<', '<=') else float('-inf')
    v = np.where(ok, v, np.nan)
    known = ~np.isnan(v)
    meets = np.zeros(len(rows), dtype=bool)
    meets[known] = req.meets(v[known])
    n, s = len(rows), int(meets.sum())
    violators = [ids[i] for i in _by_severity(v, meets, req)]
    res = {'requirement': req.text, 'metric': req.metric, 'statistic': req.stat_key,
           'op': req.op, 'threshold': req.threshold, 'runs': n, 'runs_with_value':
           int(known.sum()), 'runs_meeting': s, 'runs_violating': n - s,
           'violating_run_ids': violators}
    if n == 0:
        res.update(verdict='INSUFFICIENT RUNS', detail='no runs')
        return res
    filled = np.where(known, v, worst)
    if req.statistic == 'quantile':
        _quantile_verdict(req, res, filled, s, n)
    else:
        _sample_verdict(req, res, filled, v, known, n)
    return res


def _by_severity(v, meets, req):
    bad = [i for i in range(len(v)) if not meets[i]]
    sign = -1.0 if req.op in ('<', '<=') else 1.0
    return sorted(bad, key=lambda i: (not np.isnan(v[i]), sign * v[i] if not np.isnan(v[i])
                                      else 0.0))


def _quantile_verdict(req, res, filled, s, n):
    from scipy import stats
    f, c = req.needed_fraction(), req.confidence
    conf = float(stats.binom.cdf(s - 1, n, f)) if s > 0 else 0.0
    lower, upper = clopper_pearson(s, n, c)
    need = runs_needed(f, c)
    res.update(sample_value=float(np.quantile(filled, req.q, method='inverted_cdf')),
               confidence=c, confidence_population_meets=conf,
               meeting_fraction_lower_bound=lower, meeting_fraction_upper_bound=upper,
               needed_fraction=f, runs_needed_without_violation=need)
    if conf >= c:
        verdict = 'PASS'
        detail = ('%.1f %% confident the population %s (>= %.0f %% required)'
                  % (100 * conf, _pop_text(req), 100 * c))
    elif upper < f:
        verdict = 'FAIL'
        detail = ('%d of %d runs violate it: at %.0f %% confidence at most %.1f %% of the '
                  'population meets the bound, below the %.1f %% needed'
                  % (n - s, n, 100 * c, 100 * upper, 100 * f))
    elif n < need:
        verdict = 'INSUFFICIENT RUNS'
        detail = ('%d runs cannot demonstrate it at %.0f %% confidence: that needs at least %d '
                  'runs without a violation (now %.1f %% confident)' % (n, 100 * c, need,
                                                                       100 * conf))
    else:
        verdict = 'FAIL'
        detail = ('not demonstrated: %d of %d runs violate it, %.1f %% confident (< %.0f %% '
                  'required)' % (n - s, n, 100 * conf, 100 * c))
    res.update(verdict=verdict, detail=detail)


def _pop_text(req):
    return 'p%g %s %g' % (100 * req.q, req.op, req.threshold)


def _sample_verdict(req, res, filled, v, known, n):
    missing = n - int(known.sum())
    if req.statistic == 'mean':
        value = float(np.mean(v[known])) if known.any() else float('nan')
    else:
        value = float(np.max(filled) if req.statistic == 'max' else np.min(filled))
    res['sample_value'] = value
    if missing:
        res.update(verdict='FAIL', detail='%d of %d runs have no value (FAILED or missing '
                   'metric); a sample %s needs them all' % (missing, n, req.statistic))
    elif req.meets(value):
        res.update(verdict='PASS', detail='sample %s %g %s %g over %d runs'
                   % (req.statistic, value, req.op, req.threshold, n))
    else:
        res.update(verdict='FAIL', detail='sample %s %g violates %s %g (%d runs violate it)'
                   % (req.statistic, value, req.op, req.threshold, res['runs_violating']))
