"""The campaign report: DIR/report.md, DIR/summary.json and DIR/fig_*.png (matplotlib Agg).

Sections: the campaign (spec, engine, counts), the requirement verdicts with the population
confidence and the runs that break each one, the runs that did not run (engine failures:
no requirement, statistic or figure counts them), FAILED runs with their errors, statistics of
the metrics, the inputs that drive each metric most (Spearman rank correlation over the OK
runs), the worst runs with their `adcs_campaign rerun DIR ID` commands, and the figures:
per metric a histogram and an empirical CDF with the requirement line, and a scatter of the
metric against its 2-3 strongest inputs. Everything comes from DIR/campaign.sqlite.
"""

import json
import math
import os
import sys

import numpy as np

import adcs_names as names

from . import faults as faults_mod
from . import requirements as req_mod
from . import runner
from . import spec as spec_mod
from .storage import Store

KEY_METRICS = ('detumble_time_s', 'rate_after_fine_deg_s', 'propellant_total_g',
               'propellant_detumble_g', 'propellant_per_orbit_g', 'peak_wheel_momentum_nms',
               'peak_wheel_momentum_fraction', 'SUN_POINTING_steady_error_p95_deg',
               'EARTH_POINTING_steady_error_p95_deg', 'pointing_error_p95_deg',
               'estimation_error_p95_deg', 'star_tracker_availability', 'desaturations')
TOP_INPUTS = 3
WORST_RUNS = 5
QUANTILES = (0.05, 0.5, 0.95, 0.99)


def _log(msg):
    sys.stderr.write('adcs_campaign: %s\n' % msg)


def _finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def _g(x, digits=4):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return 'n/a'
    if isinstance(x, float) and math.isinf(x):
        return 'never' if x > 0 else '-inf'
    return '%.*g' % (digits, x)


# -- statistics --

def metric_stats(rows, metric):
    v = req_mod.metric_values([r for r in rows if req_mod.has_metrics(r)], metric)
    finite = v[np.isfinite(v)]
    out = {'runs_with_value': int(np.sum(~np.isnan(v))), 'never': int(np.sum(np.isinf(v)))}
    if finite.size:
        out.update(mean=float(finite.mean()), std=float(finite.std(ddof=1)) if finite.size > 1
                   else 0.0, min=float(finite.min()), max=float(finite.max()))
        for q in QUANTILES:
            out['p%g' % (100 * q)] = float(np.quantile(finite, q))
    return out


def _numeric(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def input_columns(rows):
    """The numeric in_* columns that vary (a fault's kind is a name: not correlated)."""
    cols = sorted(set(k for r in rows for k in r if k.startswith('in_')))
    return [c for c in cols
            if all(_numeric(r[c]) for r in rows if r.get(c) is not None)
            and len(set(r.get(c) for r in rows if r.get(c) is not None)) > 1]


def sensitivities(rows, metric, inputs):
    """[(input, Spearman rho)] by |rho|, over the runs with a value (never = largest)."""
    import pandas as pd
    ok = [r for r in rows if req_mod.has_metrics(r)]
    y = pd.Series(req_mod.metric_values(ok, metric)).replace(np.inf, np.finfo(float).max)
    if y.notna().sum() < 4 or y.nunique() < 2:
        return []
    X = pd.DataFrame([{c: r.get(c) for c in inputs} for r in ok], dtype=float)
    rho = X.corrwith(y, method='spearman').dropna()
    order = rho.abs().sort_values(ascending=False).index[:TOP_INPUTS]
    return [(c, float(rho[c])) for c in order]


def violation_drivers(rows, verdict, inputs):
    """[(input, Spearman rho)] between 'breaks the requirement' (1/0) and each input."""
    import pandas as pd
    if len(rows) < 4:
        return []
    bad = set(verdict['violating_run_ids'])
    y = pd.Series([1.0 if r['run_id'] in bad else 0.0 for r in rows])
    if y.nunique() < 2:
        return []
    X = pd.DataFrame([{c: r.get(c) for c in inputs} for r in rows], dtype=float)
    rho = X.corrwith(y, method='spearman').dropna()
    order = rho.abs().sort_values(ascending=False).index[:TOP_INPUTS]
    return [(c, float(rho[c])) for c in order]


def worst_runs(rows, req, n=WORST_RUNS):
    """The n runs farthest on the wrong side of (or closest to) the bound, FAILED first."""
    if req.fault_kind is not None:
        rows = [r for r in rows if r.get('in_fault_kind') == req.fault_kind]
    vals = req_mod.metric_values(rows, req.metric)
    sign = 1.0 if req.op in ('<', '<=') else -1.0
    keyed = []
    for r, v in zip(rows, vals):
        failed = not req_mod.has_metrics(r) or np.isnan(v)
        keyed.append((0 if failed else 1, -sign * v if not np.isnan(v) else 0.0, r['run_id'],
                      r, v))
    keyed.sort(key=lambda t: (t[0], t[1], t[2]))
    return [(t[3], t[4]) for t in keyed[:n]]


# -- figures --

def _plt():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def figure_distribution(rows, metric, reqs, path):
    plt = _plt()
    v = req_mod.metric_values([r for r in rows if req_mod.has_metrics(r)], metric)
    finite = np.sort(v[np.isfinite(v)])
    if finite.size < 2:
        return None
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    ax1.hist(finite, bins=min(30, max(5, finite.size // 3)), color='tab:blue', alpha=0.8)
    ax1.set_xlabel(metric)
    ax1.set_ylabel('runs')
    n_all = v.size
    ax2.step(finite, np.arange(1, finite.size + 1) / n_all, where='post', color='tab:blue')
    ax2.set_xlabel(metric)
    ax2.set_ylabel('fraction of runs <= x')
    ax2.set_ylim(0, 1.02)
    for req in reqs:
        for ax in (ax1, ax2):
            ax.axvline(req.threshold, color='tab:red', ls='--', lw=1.2)
        if req.q is not None:
            ax2.axhline(req.q, color='tab:gray', ls=':', lw=1)
        ax2.annotate(req.text, (req.threshold, 0.05), color='tab:red', fontsize=8,
                     rotation=90, ha='right', va='bottom')
    never, missing = int(np.sum(np.isinf(v))), int(np.sum(np.isnan(v)))
    title = '%s: %d runs' % (metric, v.size) + (', %d never' % never if never else '') + (
        ', %d without a value' % missing if missing else '')
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return os.path.basename(path)


def figure_scatter(rows, metric, sens, reqs, path):
    if not sens:
        return None
    plt = _plt()
    ok = [r for r in rows if req_mod.has_metrics(r)]
    y = req_mod.metric_values(ok, metric)
    bad = np.zeros(len(ok), dtype=bool)
    for req in reqs:
        known = ~np.isnan(y)
        bad |= known & ~req.meets(np.where(known, y, 0.0))
    fig, axes = plt.subplots(1, len(sens), figsize=(4 * len(sens), 3.6), squeeze=False)
    for ax, (col, rho) in zip(axes[0], sens):
        x = np.array([r.get(col) if r.get(col) is not None else np.nan for r in ok], float)
        yy = np.where(np.isfinite(y), y, np.nan)
        ax.scatter(x[~bad], yy[~bad], s=14, color='tab:blue', label='meets')
        if bad.any():
            ax.scatter(x[bad], yy[bad], s=18, color='tab:red', label='violates')
        for req in reqs:
            ax.axhline(req.threshold, color='tab:red', ls='--', lw=1)
        ax.set_xlabel(col[3:])
        ax.set_title('Spearman rho %+.2f' % rho, fontsize=10)
    axes[0][0].set_ylabel(metric)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return os.path.basename(path)


# -- the report --

def _load(out_dir):
    store = Store(out_dir)
    try:
        base = store.load_base()
        spec = spec_mod.from_stored(store.meta('spec'), base)
        meta = {k: store.meta(k) for k in ('adcs_sim', 'adcs_sim_sha256', 'created_utc',
                                           'run_timeout_s', 'runs_requested', 'last_session',
                                           'base_config_sha256')}
        rows = store.rows()
    finally:
        store.close()
    return spec, meta, rows


def runs_that_ran(stored):
    """The stored runs but those that did not run (engine failures)."""
    return [r for r in stored if r.get('failure') != runner.ENGINE]


def analyse(spec, stored):
    """The numbers of the report (what summary.json holds), over the runs that ran."""
    rows = runs_that_ran(stored)
    verdicts = [req_mod.evaluate(r, rows) for r in spec.requirements]
    present = set(k for r in rows for k, v in r.items() if v is not None)
    metrics = list(dict.fromkeys([r.metric for r in spec.requirements] +
                                 [m for m in KEY_METRICS if m in present]))
    inputs = input_columns(rows)
    return {
        'campaign': spec.name, 'seed': spec.seed, 'runs': len(rows),
        'runs_ok': sum(r['status'] == 'OK' for r in rows),
        'runs_failed': sum(r['status'] != 'OK' for r in rows),
        'runs_not_run': len(stored) - len(rows),
        'requirements': verdicts,
        'failed_runs': [{'run_id': r['run_id'], 'error': r['error'], 'kind': r['failure']}
                        for r in rows if r['status'] != 'OK'],
        'not_run': [{'run_id': r['run_id'], 'error': r['error']} for r in stored
                    if r.get('failure') == runner.ENGINE],
        'metrics': {m: metric_stats(rows, m) for m in metrics},
        'sensitivities': {m: sensitivities(rows, m, inputs) for m in metrics},
        'violation_drivers': {v['requirement']: violation_drivers(rows, v, inputs)
                              for v in verdicts},
        'ended_unpointed': ended_unpointed(rows),
        'false_alarms': false_alarms(rows, spec.confidence),
        'faults': fault_table(rows),
    }


SAFE = names.MODES[names.mode.SAFE]


def ended_unpointed(rows):
    """Runs that ended in SAFE or failed: id, final mode and its reason."""
    return [{'run_id': r['run_id'], 'final_mode': r.get('final_mode'),
             'reason': r.get('final_mode_reason') or r.get('error') or ''}
            for r in rows if r.get('final_mode') == SAFE or r['status'] != 'OK']


def false_alarms(rows, confidence):
    """Runs without an injected fault that declared one or entered SAFE: the count, the rate
    per run and its one-sided Clopper-Pearson upper bound at the campaign's confidence."""
    clean = [r for r in rows if r.get('in_fault_kind') is None and req_mod.has_metrics(r)]
    if not clean:
        return None
    alarms = [r['run_id'] for r in clean
              if (r.get('fault_declaration_count') or 0) > 0 or (r.get('safe_entries') or 0) > 0]
    n, k = len(clean), len(alarms)
    upper = req_mod.clopper_pearson(k, n, confidence)[1]
    return {'runs': n, 'alarms': k, 'rate': k / n, 'upper_bound': upper,
            'confidence': confidence, 'run_ids': alarms[:50]}


def fault_table(rows):
    """Per injected fault kind: runs, detection and correct-isolation rates, latency
    p50 / p99, wrong isolations, pointing restored within an orbit, propellant after."""
    out = []
    for kind in faults_mod.KINDS:
        runs = [r for r in rows if r.get('in_fault_kind') == kind]
        if not runs:
            continue

        def rate(key):
            v = [r[key] for r in runs if r.get(key) is not None]
            return (float(np.mean(v)), len(v)) if v else (None, 0)

        lat = np.array([r['fault_latency_s'] for r in runs
                        if r.get('fault_latency_s') is not None], dtype=float)
        prop = np.array([r['propellant_after_fault_g'] for r in runs
                         if r.get('propellant_after_fault_g') is not None], dtype=float)
        out.append({
            'kind': kind, 'runs': len(runs),
            'detection_rate': rate('fault_detected')[0],
            'isolation_rate': rate('fault_isolated')[0],
            'latency_p50_s': float(np.quantile(lat, 0.5)) if lat.size else None,
            'latency_p99_s': float(np.quantile(lat, 0.99)) if lat.size else None,
            'latency_max_s': float(lat.max()) if lat.size else None,
            'wrong_isolations': int(sum(r.get('fault_wrong_isolations') or 0 for r in runs)),
            'restored_rate': rate('fault_restored_within_orbit')[0],
            'propellant_after_p50_g': float(np.quantile(prop, 0.5)) if prop.size else None,
            'propellant_after_max_g': float(prop.max()) if prop.size else None,
            'safe_rate': float(np.mean([(r.get('safe_entries') or 0) > 0 for r in runs])),
        })
    return out


def write_report(out_dir, log=_log, figures=True):
    """Write report.md, summary.json and the figures; returns the summary dict."""
    spec, meta, stored = _load(out_dir)
    summary = analyse(spec, stored)
    summary['meta'] = meta
    rows = runs_that_ran(stored)
    figs = {}
    if figures:
        for m in summary['metrics']:
            reqs = [r for r in spec.requirements if r.metric == m]
            figs[m] = [f for f in (
                figure_distribution(rows, m, reqs, os.path.join(out_dir, 'fig_%s.png' % m)),
                figure_scatter(rows, m, summary['sensitivities'][m], reqs,
                               os.path.join(out_dir, 'fig_%s_inputs.png' % m))) if f]
    with open(os.path.join(out_dir, 'summary.json'), 'w') as f:
        json.dump(_finite_json(summary), f, indent=1, sort_keys=True, default=_json_default,
                  allow_nan=False)
    with open(os.path.join(out_dir, 'report.md'), 'w') as f:
        f.write(markdown(out_dir, spec, meta, rows, summary, figs))
    if summary['runs_not_run']:
        log('%d runs did not run (engine failure; report.md lists them): the verdicts are over '
            'the %d runs that ran' % (summary['runs_not_run'], summary['runs']))
    for v in summary['requirements']:
        log('%-18s %s: %s' % (v['verdict'], v['requirement'], v['detail']))
    for e in summary['ended_unpointed'][:10]:
        log('run %d ended in %s: %s' % (e['run_id'], e['final_mode'] or 'no mode',
                                        (e['reason'] or '').split(' [')[0]))
    if len(summary['ended_unpointed']) > 10:
        log('... %d more runs ended in SAFE or failed (report.md)'
            % (len(summary['ended_unpointed']) - 10))
    fa = summary['false_alarms']
    if fa is not None:
        log('false alarms: %d of %d runs without an injected fault declared one or entered '
            'SAFE (rate %.4f per run, < %.4f at %g %% confidence)'
            % (fa['alarms'], fa['runs'], fa['rate'], fa['upper_bound'], 100 * fa['confidence']))
    for f in summary['faults']:
        log('fault %-27s %3d runs: detected %s, isolated %s, latency p50 %s / p99 %s s, '
            'restored within an orbit %s' % (
                f['kind'], f['runs'], _pct(f['detection_rate']), _pct(f['isolation_rate']),
                _g(f['latency_p50_s']), _g(f['latency_p99_s']), _pct(f['restored_rate'])))
    log('report: %s' % os.path.join(out_dir, 'report.md'))
    return summary


def _pct(x):
    return 'n/a' if x is None else '%.1f %%' % (100 * x)


def _finite_json(x):
    """Non-finite numbers as null (strict JSON; `never`/`missing` are explained in the
    report)."""
    if isinstance(x, dict):
        return {k: _finite_json(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite_json(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _json_default(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    raise TypeError(type(x))


def markdown(out_dir, spec, meta, rows, summary, figs):
    lines = ['# Monte Carlo campaign `%s`' % spec.name, '']
    if spec.description:
        lines += [spec.description.strip(), '']
    lines += _campaign_section(out_dir, spec, meta, summary)
    lines += _requirements_section(out_dir, spec, rows, summary)
    lines += _not_run_section(out_dir, summary)
    lines += _failed_section(summary)
    lines += _unpointed_section(summary)
    lines += _false_alarm_section(summary)
    lines += _fault_section(summary)
    lines += _metrics_section(summary)
    lines += _worst_section(out_dir, spec, rows)
    lines += _figures_section(figs)
    lines += _dispersions_section(spec)
    return '\n'.join(lines) + '\n'


def _campaign_section(out_dir, spec, meta, s):
    m = spec.mission
    session = meta.get('last_session') or {}
    out = ['## Campaign', '',
           '| | |', '|---|---|',
           '| runs | %d ran (%d OK, %d FAILED)%s of %s requested |' % (
               s['runs'], s['runs_ok'], s['runs_failed'], ', %d did not run (engine failure)'
               % s['runs_not_run'] if s['runs_not_run'] else '', meta.get('runs_requested')),
           '| master seed | %d |' % spec.seed,
           '| mission | %s s, %s, estimator %s |' % (_g(m['duration_s'], 6) if m['duration_s']
                                                     else 'configuration default',
                                                     m['actuators'], m['estimator'] or
                                                     'configuration default'),
           '| base configuration | %s (sha256 %s) |' % (m['config_dir'],
                                                       (meta.get('base_config_sha256') or '')[:12]),
           '| adcs_sim | %s (sha256 %s) |' % (meta.get('adcs_sim'),
                                               (meta.get('adcs_sim_sha256') or '')[:12]),
           '| run timeout | %s s |' % _g(meta.get('run_timeout_s')),
           '| started | %s |' % meta.get('created_utc')]
    if session:
        out.append('| last session | %d runs in %.1f s on %s: %.1f runs/min |' % (
            session['runs'], session['wall_s'], session['engine'], session['runs_per_min']))
    return out + ['', 'Data: `%s`; rerun any run with `adcs_campaign rerun %s ID`.' % (
        os.path.join(out_dir, 'campaign.sqlite'), out_dir), '']


def _requirements_section(out_dir, spec, rows, s):
    out = ['## Requirements', '']
    if not s['requirements']:
        return out + ['No requirements in the spec.', '']
    out += ['| requirement | verdict | sample value | runs violating | confidence that the '
            'population meets it | detail |', '|---|---|---|---|---|---|']
    for v in s['requirements']:
        conf = v.get('confidence_population_meets')
        out.append('| `%s` | **%s** | %s | %d of %d | %s | %s |' % (
            v['requirement'], v['verdict'], _sample_text(v), v['runs_violating'],
            v['runs'], '%.1f %% (required %.0f %%)' % (100 * conf, 100 * v['confidence'])
            if conf is not None else 'n/a (sample statement)', v['detail']))
    out.append('')
    for v in s['requirements']:
        if v['violating_run_ids']:
            ids = v['violating_run_ids']
            drivers = s['violation_drivers'].get(v['requirement'])
            out.append('- `%s` broken by run%s %s%s%s' % (
                v['requirement'], 's' if len(ids) > 1 else '', ', '.join(map(str, ids[:25])),
                ' (+%d more)' % (len(ids) - 25) if len(ids) > 25 else '',
                '; inputs most associated with breaking it (Spearman rho): %s'
                % ', '.join('%s %+.2f' % (c[3:], r) for c, r in drivers) if drivers else ''))
    out += ['', 'Percentile verdicts: one-sided Clopper-Pearson confidence that the population '
            'percentile meets the bound (a run without the metric - crashed, timed out, refused, '
            'or never produced it - counts as violating; a run that did not run, an engine '
            'failure, is not counted); `INSUFFICIENT RUNS` when even N runs '
            'without a violation could not reach the confidence. max/min/mean are statements '
            'about the sample. A sample value `missing` is a run without the metric.', '']
    return out


def _sample_text(v):
    x = v.get('sample_value')
    if x is not None and math.isinf(x):
        return 'never' if v['metric'] in req_mod.NEVER_SENTINEL else 'missing'
    return _g(x)


def _not_run_section(out_dir, s):
    if not s['not_run']:
        return []
    out = ['## Runs that did not run (engine failure)', '',
           '%d runs: no requirement, statistic or figure counts them. `adcs_campaign run --out '
           '%s --runs N --resume` runs them again.' % (len(s['not_run']), out_dir), '']
    return out + _run_table(s['not_run'])


def _failed_section(s):
    if not s['failed_runs']:
        return []
    return ['## FAILED runs', ''] + _run_table(s['failed_runs'], kinds=True)


def _unpointed_section(s):
    if not s['ended_unpointed']:
        return []
    out = ['## Runs that ended in SAFE or failed', '', '| run | final mode | reason |',
           '|---|---|---|']
    for e in s['ended_unpointed'][:50]:
        out.append('| %d | %s | %s |' % (e['run_id'], e['final_mode'] or '-',
                                         (e['reason'] or '').replace('|', '/')[:300]))
    return out + ['']


def _false_alarm_section(s):
    fa = s['false_alarms']
    if fa is None:
        return []
    return ['## False alarms', '',
            '%d of %d runs without an injected fault declared a fault or entered SAFE: %.4f '
            'per run, below %.4f at %g %% confidence (one-sided Clopper-Pearson)%s.'
            % (fa['alarms'], fa['runs'], fa['rate'], fa['upper_bound'], 100 * fa['confidence'],
               ('; runs ' + ', '.join(str(i) for i in fa['run_ids'])) if fa['run_ids'] else ''),
            '']


def _fault_section(s):
    if not s['faults']:
        return []
    out = ['## Fault handling (one injected fault per run)', '',
           'Detected: a fault declaration, SAFE, or (blackout, bias step) the estimator on the '
           'gyro alone, after the start; isolated: the declaration names the injected unit and '
           'kind (n/a: nothing to isolate); restored: the pointing error stays below 1 deg '
           '(the mission\'s own re-pointings aside) within one orbit of the start.', '',
           '| fault | runs | detected | isolated | latency p50 / p99 / max [s] | wrong '
           'isolations | restored within an orbit | entered SAFE | propellant after p50 / max '
           '[g] |', '|---|---|---|---|---|---|---|---|---|']
    for f in s['faults']:
        out.append('| %s | %d | %s | %s | %s / %s / %s | %d | %s | %s | %s / %s |' % (
            f['kind'], f['runs'], _pct(f['detection_rate']), _pct(f['isolation_rate']),
            _g(f['latency_p50_s']), _g(f['latency_p99_s']), _g(f['latency_max_s']),
            f['wrong_isolations'], _pct(f['restored_rate']), _pct(f['safe_rate']),
            _g(f['propellant_after_p50_g']), _g(f['propellant_after_max_g'])))
    return out + ['']


def _run_table(runs, kinds=False):
    out = ['| run | %serror |' % ('kind | ' if kinds else ''), '|---|%s---|'
           % ('---|' if kinds else '')]
    for f in runs[:50]:
        out.append('| %d | %s%s |' % (f['run_id'], '%s | ' % f['kind'] if kinds else '',
                                      (f['error'] or '').replace('|', '/')[:300]))
    if len(runs) > 50:
        out.append('| ... | %s%d more (campaign.sqlite) |' % ('| ' if kinds else '',
                                                              len(runs) - 50))
    return out + ['']


def _metrics_section(s):
    out = ['## Metrics (runs with sound metrics: OK, or FAILED only for a missing one)', '',
           '| metric | runs | mean | std | min | p5 | p50 | p95 | p99 | max | top inputs '
           '(Spearman rho) |', '|---|---|---|---|---|---|---|---|---|---|---|']
    for m, st in s['metrics'].items():
        sens = ', '.join('%s %+.2f' % (c[3:], r) for c, r in s['sensitivities'][m])
        n = '%d' % st['runs_with_value'] + (' (%d never)' % st['never'] if st['never'] else '')
        out.append('| %s | %s | %s |' % (m, n, ' | '.join(
            _g(st.get(k)) for k in ('mean', 'std', 'min', 'p5', 'p50', 'p95', 'p99', 'max'))
            + ' | ' + (sens or '-')))
    return out + ['']


def _worst_section(out_dir, spec, rows):
    out = ['## Worst runs', '']
    for req in spec.requirements:
        out += ['`%s`:' % req.text, '', '| run | %s | status | rerun |' % req.metric,
                '|---|---|---|---|']
        for r, v in worst_runs(rows, req):
            out.append('| %d | %s | %s | `adcs_campaign rerun %s %d` |' % (
                r['run_id'], _g(v, 6), r['status'], out_dir, r['run_id']))
        out.append('')
    return out


def _figures_section(figs):
    out = ['## Figures', '']
    for m, files in figs.items():
        for f in files:
            out.append('![%s](%s)' % (m, f))
    return out + ['']


def _dispersions_section(spec):
    out = ['## Dispersions (truth only; the flight software keeps the nominal values)', '',
           '| parameter | configuration key | distribution |', '|---|---|---|']
    for name, d in spec.dispersions.items():
        out.append('| %s | %s%s | %s |' % (name, d.param.key.replace('{unit}', '*'),
                                           ' (both sides)' if d.param.both_sides else '',
                                           d.dist.describe()))
    return out + ['']
