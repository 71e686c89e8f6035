"""metrics.json and summary.md from analysed bags."""

import functools
import json
import math
import os

import numpy as np

import adcs_names as names

from . import analysis
from . import bagio

# The report column: the report's numbers are the C++ table kReportReference
# (analysis.report_reference), the wheel momentum's reference the configured limit.
POINTING_ERROR_REFERENCE = 'smaller with wheels'  # the report compares, it gives no number
PRETTY = {'wheels_and_jets': 'wheels + jets', 'jets': 'jets only', 'unknown': 'unknown'}


def clean(obj):
    """obj with numpy scalars/arrays turned into Python values and NaN/inf into None."""
    if isinstance(obj, dict):
        return dict((str(k), clean(v)) for k, v in obj.items())
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return clean(obj.tolist())
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    return obj


@functools.lru_cache(maxsize=1)
def _report_reference():
    """analysis.report_reference(), asked once."""
    return analysis.report_reference()


def report_reference(runs):
    """The report column's numbers: the C++ table (analysis.report_reference; "n/a" entries
    and a "missing" reason without adcs_bag_metrics) and the wheel momentum limit of the first
    run's configuration ("wheel_momentum_limit_nms")."""
    table, why = _report_reference()
    ref = dict((k, table.get(k, 'n/a'))
               for k in ('detumble_time', 'rate_after_fine', 'propellant_per_orbit'))
    ref['wheel_momentum_limit_nms'] = runs[0].cfg.wheel_max_momentum_nms
    if why:
        ref['missing'] = why
    return ref


def write_metrics_json(runs, path, comparison_figures=()):
    """metrics.json: {"bags": [metrics of each bag, with its figures], "comparison_figures",
    "report_reference" (report_reference)}."""
    doc = {'bags': [dict(a.metrics, figures=a.figures, figures_not_drawn=a.figures_skipped)
                    for a in runs],
           'comparison_figures': list(comparison_figures),
           'report_reference': report_reference(runs)}
    with open(path, 'w') as f:
        json.dump(clean(doc), f, indent=2, sort_keys=False)
        f.write('\n')
    return path


def _num(x, fmt='%.4g'):
    return 'n/a' if x is None or (isinstance(x, float) and not math.isfinite(x)) else fmt % x


def _stats(s, fmt='%.3g'):
    """'mean / p95 / max' of a {'mean', 'p95', 'max'} (analysis.summary_stats, stats)."""
    if not s or s.get('mean') is None:
        return 'n/a'
    return '%s / %s / %s' % (_num(s['mean'], fmt), _num(s['p95'], fmt), _num(s['max'], fmt))


def _rows(runs):
    """[(label, [cell per run], report cell)] of the summary table."""
    rows = []

    def row(label, fn, ref=''):
        rows.append((label, [fn(a.metrics) for a in runs], ref))

    row('actuator configuration', lambda m: PRETTY.get(m['actuator_config'],
                                                        m['actuator_config']))
    row('bag', lambda m: '`%s` (%.0f MB, read in %.1f s)' % (
        os.path.basename(m['bag']), m['bag_size_mb'], m['read_time_s']))
    row('mission duration [s]', lambda m: _num(m.get('duration_s'), '%.1f'))
    row('recording complete', lambda m: 'yes' if m['recording']['complete'] else (
        '**NO**: ' + '; '.join(m['recording']['problems'])))
    row('truth ticks in bag / expected (duration/dt + 1)', lambda m: (
        '%d / %d (%d missing in %d gap(s))' % (
            m['ticks']['ticks_in_bag'], m['ticks']['ticks_expected'],
            m['ticks']['ticks_missing'], m['ticks']['n_gaps']) if m.get('ticks') else 'n/a'))
    _mission_rows(row, runs)
    row('late / rejected commands', lambda m: (
        '%s / %s' % (m['lockstep']['late_commands'], m['lockstep']['rejected_commands'])
        if m.get('lockstep') else 'no lockstep diagnostics in the bag'))
    row('mean real-time factor (sim s / wall s)', lambda m: (
        _num(m['lockstep']['real_time_factor_mean'], '%.1f') if m.get('lockstep')
        else 'no lockstep diagnostics in the bag'))
    return rows


def _mission_rows(row, runs):
    """The mission's rows (the summary's keys, adcs_bag_metrics) through row(label, fn, ref)."""
    # The pointed modes the runs visited, in mode order (the summary's <MODE>_error_* keys).
    ref = report_reference(runs)
    modes = [name for name in names.MODES
             if any(a.metrics.get(name + '_error_mean_deg') is not None for a in runs)]
    row('detumble: first t with true abs(omega) < 1 deg/s [s]',
        lambda m: _num(m.get('detumble_time_s'), '%.1f'), ref['detumble_time'])
    row('rate after the fine phase (first SLEW tick) [deg/s]',
        lambda m: _num(m.get('rate_after_fine_deg_s'), '%.4f'), ref['rate_after_fine'])
    row('first SLEW tick [s]', lambda m: _num(m.get('first_slew_t_s'), '%.1f'))
    for name in modes:
        row('error angle %s mean / p95 / max [deg]' % name,
            lambda m, n=name: _stats(analysis.summary_stats(m, n + '_error')))
    row('error angle after the slew (Sun, Earth, desat.) mean / p95 / max [deg]',
        lambda m: _stats(analysis.summary_stats(m, 'pointing_error')),
        POINTING_ERROR_REFERENCE)
    row('propellant per orbit in pointing [g]',
        lambda m: _num(m.get('propellant_per_orbit_g'), '%.4g'), ref['propellant_per_orbit'])
    row('propellant in detumbling (until the first SLEW tick) [g]',
        lambda m: _num(m.get('propellant_detumble_g'), '%.4g'))
    row('total propellant (after the last tick) [g]',
        lambda m: _num(m.get('propellant_total_g'), '%.4f'))
    row('peak abs(h_i) of the wheels [N m s]', lambda m: (
        '%s (wheels: %s)' % (
            _num(m.get('peak_wheel_momentum_nms'), '%.5f'),
            ', '.join('%.4f' % h for h in m['peak_wheel_momentum_per_wheel_nms']))
        if m.get('peak_wheel_momentum_per_wheel_nms') else 'n/a'),
        'limit %s' % _num(ref['wheel_momentum_limit_nms'], '%.3f'))
    row('star-tracker availability from the first SLEW on',
        lambda m: _num(None if m.get('star_tracker_availability') is None
                       else 100 * m['star_tracker_availability'], '%.2f %%'))
    row('gyro-propagation (source 2) fraction / intervals', lambda m: (
        '%s / %d' % (_num(100 * m['gyro_propagation_fraction'], '%.2f %%'),
                     m['gyro_propagation_intervals'])
        if m.get('gyro_propagation_fraction') is not None else 'n/a'))
    row('estimation error from the first SLEW on (as the monitor) mean / p95 / max [deg]',
        lambda m: _stats(analysis.summary_stats(m, 'estimation_error'), '%.4g'))
    row('estimation error, every valid estimate, mean / p95 / max [deg]',
        lambda m: _stats(m.get('estimation_error_all_deg'), '%.4g'))


def _table(runs):
    header = ['quantity'] + [PRETTY.get(a.config_name, a.config_name) for a in runs] + [
        'report']
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    for label, cells, ref in _rows(runs):
        lines.append('| ' + ' | '.join([label] + cells + [ref]) + ' |')
    return lines


def write_summary(runs, path, comparison_figures=(), comparison_skipped=None):
    """summary.md: the comparison table, notes, figures and mode transitions per bag."""
    lines = ['# Mission analysis', '',
             'Generated by `scripts/analyze` from %s. Times are sim seconds since the epoch '
             '(ROS time - %d s). Error angles are true values: rotation angle of '
             'A_BN(truth) A_TN^T; estimation error: rotation angle of A_est A_true^T.'
             % (', '.join('`%s`' % a.path for a in runs), int(runs[0].cfg.epoch_unix_s)), '']
    lines.append('## %s' % ('Configurations side by side' if len(runs) > 1 else 'Results'))
    lines.append('')
    lines += _table(runs)
    lines.append('')
    lines.append('Propellant per orbit = (propellant at the end - at the first SLEW tick) / '
                 'pointing duration x orbit period %.2f s.' % runs[0].cfg.orbit_period_s)
    for a in runs:
        lines += ['', '## %s: `%s`' % (PRETTY.get(a.config_name, a.config_name), a.path), '']
        notes = list(a.notes)
        if a.table('lockstep') is None:
            diagnostics = bagio.TOPICS['diagnostics']
            notes.append('no lockstep statistics: ' + (
                'the bag has no %s topic' if diagnostics in a.data.missing else
                'no lockstep status in %s') % diagnostics)
        for name, why in a.figures_skipped.items():
            notes.append('figure %s not drawn: %s' % (name, why))
        gaps = (a.metrics.get('ticks') or {}).get('gaps', [])
        if gaps:
            notes.append('missing truth ticks: ' + ', '.join(
                '%.1f-%.1f s' % (g0, g1) for g0, g1 in gaps[:10]) + (
                ' and %d more' % (len(gaps) - 10) if len(gaps) > 10 else ''))
        if notes:
            lines.append('Notes:')
            lines += ['- %s' % n for n in notes]
            lines.append('')
        lines.append('Mode transitions:')
        for tr in a.data.transitions:
            lines.append('- t = %.1f s: %s (%s)' % (tr.t, tr.mode_name, tr.reason))
        if not a.data.transitions:
            lines.append('- none recorded (/fsw/mode)')
        lines += ['', 'Figures:']
        lines += ['- [%s](%s)' % (f, f) for f in a.figures]
    if len(runs) > 1:
        lines += ['', '## Comparison figures', '']
        lines += ['- [%s](%s)' % (f, f) for f in comparison_figures]
        lines += ['- %s not drawn: %s' % (f, why)
                  for f, why in sorted((comparison_skipped or {}).items())]
    with open(path, 'w') as f:
        f.write('\n'.join(lines) + '\n')
    return path
