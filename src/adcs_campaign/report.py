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


def input_columns(rows):
    cols = sorted(set(k for r in rows for k in r if k.startswith('in_')))
    return [c for c in cols if len(set(r.get(c) for r in rows if r.get(c) is not None)) > 1]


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
    }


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
    log('report: %s' % os.path.join(out_dir, 'report.md'))
    return summary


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
