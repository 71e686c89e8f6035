"""Matplotlib (Agg) figures of one or two analysed bags.

Each figure function takes a BagAnalysis (or a list of them) and a file path, draws one PNG,
and raises Skip(reason) when its data is not in the bag.
"""

import math
import os

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

import adcs_names as names  # noqa: E402

from . import analysis  # noqa: E402
from . import bagio  # noqa: E402
from . import metrics as mx  # noqa: E402

DPI = 110
COMPONENT_COLORS = ['tab:blue', 'tab:orange', 'tab:green', 'tab:red']
MODE_COLORS = {
    names.mode.SLEW: '#ffd8a8',
    names.mode.SUN_POINTING: '#fff3bf',
    names.mode.EARTH_POINTING: '#d0ebff',
    names.mode.DESATURATION: '#9775fa',
    names.mode.SAFE: '#ffc9c9',
}
DISTURBANCES = [('gravity_gradient', 'gravity gradient'), ('drag', 'aerodynamic drag'),
                ('magnetic', 'magnetic'), ('srp', 'solar radiation pressure')]
PRETTY_CONFIG = {'wheels_and_jets': 'wheels + jets', 'jets': 'jets only', 'unknown': 'unknown'}
# The report shows the end of detumbling from t = 2000 s (figs. 5, 6).
ZOOM_FROM_S = 2000.0
DUTY_WINDOW_S = 10.0  # window of the jet duty-cycle curve in fig. 7 [s]
ESTIMATION_BINS = 400  # bins of the estimation-error statistics curve


class Skip(Exception):
    """The figure cannot be drawn; the message says which data is missing."""


def _need(a, series=(), tables=()):
    tp = bagio.TOPICS
    topics = {'state': tp['state'], 'error': '%s and %s' % (tp['state'], tp['torque']),
              'disturbances': tp['disturbances'],
              'estimation': '%s and %s' % (tp['state'], tp['attitude']),
              'actuators': tp['actuators'],
              'lockstep': '%s (truth lockstep status)' % tp['diagnostics']}
    for s in series:
        if s not in a.series:
            raise Skip('needs %s' % topics.get(s, s))
    for t in tables:
        if a.table(t) is None:
            raise Skip('needs %s' % topics.get(t, t))


def _label(a):
    return '%s, %s' % (PRETTY_CONFIG.get(a.config_name, a.config_name),
                       os.path.basename(a.path))


def _gapped(t, y, dt):
    """t, y with a NaN row inserted after every gap, so lines break at gaps. A gap is a step
    over 1.5 times the series' own sampling step: the larger of dt and the median step (a
    topic the default record profile keeps at 1 Hz is not all gaps)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(t) > 1:
        dt = max(dt, float(np.median(np.diff(t))))
    gaps = np.flatnonzero(np.diff(t) > 1.5 * dt) + 1
    if not len(gaps):
        return t, y
    nan_row = np.full((len(gaps),) + y.shape[1:], np.nan)
    return (np.insert(t, gaps, t[gaps - 1] + dt),
            np.insert(y, gaps, nan_row, axis=0))


def _log_limits(ax, *arrays):
    """Log y limits spanning at least two decades, so that the tick labels differ."""
    v = np.concatenate([np.ravel(np.asarray(x, dtype=float)) for x in arrays])
    v = v[np.isfinite(v) & (v > 0)]
    if not len(v):
        return
    lo, hi = np.min(v), np.max(v)
    centre = math.sqrt(lo * hi)
    ax.set_ylim(min(lo / 1.5, centre / 10), max(hi * 1.5, centre * 10))


def _binned(t, y, width_s):
    """Bin centres and the mean, 95th percentile and max of y in bins of width_s."""
    idx = np.floor((t - t[0]) / width_s).astype(int)
    bounds = np.flatnonzero(np.diff(idx)) + 1
    groups = np.split(np.arange(len(t)), bounds)
    centre = np.array([t[g].mean() for g in groups])
    return (centre, np.array([y[g].mean() for g in groups]),
            np.array([np.percentile(y[g], 95) for g in groups]),
            np.array([y[g].max() for g in groups]))


def _new(nrows=1, ncols=1, figsize=(11, 5.5), **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=figsize, squeeze=False, **kw)
    for ax in axes.flat:
        ax.grid(True, which='major', alpha=0.35)
    return fig, axes


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _shade(ax, spans, color, label, alpha=0.5):
    for i, (t0, t1) in enumerate(spans):
        ax.axvspan(t0, t1, color=color, alpha=alpha, lw=0, label=label if i == 0 else None)


def _shade_modes(ax, t, modes, dt):
    for mode, color in MODE_COLORS.items():
        spans = mx.intervals(t, modes == mode, dt)
        _shade(ax, spans, color, mx.mode_name(mode).replace('_', ' ').lower(), alpha=0.7)


def _detumble_window(a):
    end = a.t_first_slew if a.t_first_slew is not None else a.t_end
    return 0.0, end


def _mode_transition_lines(ax, a, modes=(names.mode.DETUMBLE_FINE,)):
    for tr in a.data.transitions:
        if tr.mode in modes:
            ax.axvline(tr.t, color='k', ls=':', lw=1)
            ax.annotate('%s ' % tr.mode_name.replace('_', ' ').lower(), (tr.t, 0.02),
                        xycoords=('data', 'axes fraction'), va='bottom', ha='right',
                        fontsize=8)


def disturbance_accelerations(a, path, ax=None, title=None):
    """|I^-1 T| of each disturbance torque in pointing, log y, eclipses shaded."""
    _need(a, series=('disturbances',))
    if a.t_first_slew is None:
        raise Skip('no pointing phase (no SLEW tick)')
    d = a.series['disturbances']
    sel = d['t'] >= a.t_first_slew
    if not np.any(sel):
        raise Skip('no disturbance sample in pointing')
    own = ax is None
    if own:
        fig, axes = _new()
        ax = axes[0, 0]
    _shade(ax, analysis.eclipse_intervals(a), '0.85', 'eclipse', alpha=0.6)
    for (key, name), c in zip(DISTURBANCES, COMPONENT_COLORS):
        y = d[key][sel]
        y = np.where(y > 0, y, np.nan)
        ax.semilogy(*_gapped(d['t'][sel], y, a.cfg.control_period_s), color=c, lw=0.7,
                    label=name)
    ax.set_xlim(d['t'][sel][0], d['t'][sel][-1])
    _log_limits(ax, *[d[key][sel] for key, _ in DISTURBANCES])
    ax.set_xlabel('time t [s]')
    ax.set_ylabel(r'$|\dot{\omega}| = |I^{-1} T|$ [rad/s$^2$]')
    ax.set_title(title or 'Angular acceleration from each disturbance torque, pointing (%s)'
                 % _label(a))
    ax.legend(loc='lower right', fontsize=8, ncol=5, framealpha=0.9)
    if own:
        return _save(fig, path)
    return None


def omega_detumble(a, path, zoom=False):
    """Fig. 4 / 5: true omega components [deg/s] during detumbling (fig. 5: from 2000 s)."""
    _need(a, tables=('state',))
    state = a.table('state')
    t0, t1 = _detumble_window(a)
    if zoom:
        t0 = ZOOM_FROM_S if t1 > ZOOM_FROM_S else 0.8 * t1
    sel = (state.t >= t0) & (state.t < t1 + 0.5 * a.cfg.control_period_s)
    if not np.any(sel):
        raise Skip('no truth sample in the detumbling window')
    dt = a.cfg.control_period_s
    w = np.degrees(state.omega_BN_B[sel])
    fig, axes = _new()
    ax = axes[0, 0]
    for i, name in enumerate('xyz'):
        ax.plot(*_gapped(state.t[sel], w[:, i], dt), color=COMPONENT_COLORS[i], lw=0.9,
                label=r'$\omega_%s$' % name)
    ax.plot(*_gapped(state.t[sel], np.linalg.norm(w, axis=1), dt), color='k', lw=0.9,
            ls='--', label=r'$|\omega|$')
    _mode_transition_lines(ax, a)
    ax.set_xlim(t0, state.t[sel][-1])  # from the window start: missing early ticks show
    ax.set_xlabel('time t [s]')
    ax.set_ylabel(r'true body rate $\omega_{BN}^B$ [deg/s]')
    ax.set_title('%s during detumbling%s (%s)' % (
        'True angular velocity', ', zoom from t = %.0f s' % t0 if zoom else '', _label(a)))
    ax.legend(loc='upper left', bbox_to_anchor=(1.005, 1.0), fontsize=9)
    return _save(fig, path)


def dcm_detumble(a, path):
    """Fig. 6: the nine true A_BN entries from 2000 s to the end of detumbling."""
    _need(a, tables=('state',))
    state = a.table('state')
    t0, t1 = _detumble_window(a)
    t0 = ZOOM_FROM_S if t1 > ZOOM_FROM_S else 0.0
    sel = (state.t >= t0) & (state.t < t1 + 0.5 * a.cfg.control_period_s)
    if not np.any(sel):
        raise Skip('no truth sample in the detumbling window')
    fig, axes = _new(3, 3, figsize=(12, 7.5), sharex=True, sharey=True)
    for i in range(3):
        for j in range(3):
            ax = axes[i, j]
            ax.plot(*_gapped(state.t[sel], state.A_BN[sel, i, j], a.cfg.control_period_s),
                    color=COMPONENT_COLORS[j], lw=0.9)
            ax.set_title(r'$A_{%d%d}$' % (i + 1, j + 1), fontsize=10)
            ax.set_ylim(-1.05, 1.05)
            if i == 2:
                ax.set_xlabel('time t [s]')
            if j == 0:
                ax.set_ylabel('[-]')
    fig.suptitle('True attitude DCM A_BN (ECI to BODY) during detumbling, from t = %.0f s '
                 '(%s)' % (t0, _label(a)))
    return _save(fig, path)


def jets_detumble(a, path):
    """Fig. 7: jet commands u_i (0/1) during detumbling, one subplot per jet."""
    _need(a, series=(), tables=('actuators',))
    act = a.table('actuators')
    t0, t1 = _detumble_window(a)
    sel = act.t < t1
    if not np.any(sel):
        raise Skip('no actuator command in detumbling')
    fig, axes = _new(4, 1, figsize=(11, 7.5), sharex=True)
    for j in range(4):
        ax = axes[j, 0]
        u = act.jet_on[sel, j]
        ax.fill_between(act.t[sel], 0, u, step='post', color=COMPONENT_COLORS[j], lw=0,
                        alpha=0.6, label='command (1 = open)')
        centre, duty, _, _ = _binned(act.t[sel], u, DUTY_WINDOW_S)
        ax.plot(centre, duty, color='k', lw=1.0,
                label='fraction open per %.0f s' % DUTY_WINDOW_S)
        if j == 0:
            ax.legend(loc='upper right', fontsize=8)
        ax.set_ylim(-0.1, 1.1)
        ax.set_yticks([0, 1])
        ax.set_ylabel(r'$u_%d$ [-]' % (j + 1))
        ax.set_title('jet %d: open in %.1f %% of the ticks' % (j + 1, 100 * np.mean(u)),
                     fontsize=9, loc='left')
    axes[-1, 0].set_xlabel('time t [s]')
    axes[-1, 0].set_xlim(t0, act.t[sel][-1])
    fig.suptitle('Jet commands u_i (1 = open) during detumbling (%s)' % _label(a))
    return _save(fig, path)


def _error_series(a):
    _need(a, series=('error',))
    e = a.series['error']
    if not len(e['t']):
        raise Skip('no tick with a pointing target')
    return e


def error_angle(a, path):
    """Fig. 8 / 10: true error angle alpha [deg] in pointing, log y, then after the slew."""
    e = _error_series(a)
    dt = a.cfg.control_period_s
    fig, axes = _new(2, 1, figsize=(11, 7.5))
    ax = axes[0, 0]
    _shade_modes(ax, e['t'], e['mode'], dt)
    ax.semilogy(*_gapped(e['t'], np.maximum(e['alpha_deg'], 1e-5), dt), color='k', lw=0.7,
                label=r'true $\alpha$')
    ax.set_ylabel(r'error angle $\alpha$ [deg]')
    ax.set_xlim(e['t'][0], e['t'][-1])
    _log_limits(ax, e['alpha_deg'])
    ax.set_title('True pointing error angle (rotation angle of A_BN A_TN^T), pointing modes '
                 '(%s)' % _label(a))
    ax.legend(loc='upper right', fontsize=8, ncol=5, framealpha=0.9)
    ax = axes[0 + 1, 0]
    steady = e['mode'] != names.mode.SLEW
    if np.any(steady):
        _shade_modes(ax, e['t'][steady], e['mode'][steady], dt)
        ax.plot(*_gapped(e['t'][steady], e['alpha_deg'][steady], dt), color='k', lw=0.7)
        median = np.median(e['alpha_deg'][steady])
        ax.set_ylim(0, 5 * median)
        ax.set_xlim(e['t'][steady][0], e['t'][-1])
        ax.set_title('after the slew, linear axis up to 5 x the median (median %.3g deg); '
                     'larger values (Sun/Earth switches) are in the panel above' % median,
                     fontsize=9)
    ax.set_xlabel('time t [s]')
    ax.set_ylabel(r'$\alpha$ [deg]')
    return _save(fig, path)


def propellant(a, path):
    """Fig. 9: propellant used [g] over the mission and during pointing."""
    _need(a, tables=('state',))
    state = a.table('state')
    fig, axes = _new(1, 2, figsize=(12, 5))
    ax = axes[0, 0]
    ax.plot(state.t, state.propellant_used * 1e3, color='tab:red')
    if a.t_first_slew is not None:
        ax.axvline(a.t_first_slew, color='k', ls=':', lw=1)
        ax.annotate(' first SLEW', (a.t_first_slew, 0.02), xycoords=('data', 'axes fraction'),
                    fontsize=8)
    ax.set_xlim(0, a.t_end)
    ax.set_ylim(0, max(1.05e3 * np.max(state.propellant_used), 1e-3))
    ax.set_xlabel('time t [s]')
    ax.set_ylabel('propellant used m [g]')
    ax.set_title('whole mission: %.3f g' % (state.propellant_used[-1] * 1e3), fontsize=10)
    ax = axes[0, 1]
    per_orbit = a.metrics.get('propellant_per_orbit_g')
    if a.t_first_slew is not None and per_orbit is not None:
        sel = state.t >= a.t_first_slew - 0.5 * a.cfg.control_period_s
        m = (state.propellant_used[sel] - state.propellant_used[sel][0]) * 1e3
        ax.plot(*_gapped(state.t[sel], m, a.cfg.control_period_s), color='tab:red')
        ax.set_xlim(state.t[sel][0], state.t[sel][-1])
        ax.set_ylim(0, max(1.05 * np.max(m), 1e-3))
        ax.set_title('pointing only: %.4g g in %.0f s = %.4g g per orbit (T = %.1f s)'
                     % (m[-1], state.t[sel][-1] - state.t[sel][0], per_orbit,
                        a.cfg.orbit_period_s), fontsize=10)
    else:
        ax.set_title('no pointing phase', fontsize=10)
    ax.set_xlabel('time t [s]')
    ax.set_ylabel('propellant used since the first SLEW tick [g]')
    fig.suptitle('Propellant mass used (%s)' % _label(a))
    return _save(fig, path)


def wheel_momenta(a, path):
    """Fig. 11: reaction-wheel momenta h_rw [N m s] in pointing with the +-limit."""
    _need(a, tables=('state',))
    state = a.table('state')
    t0 = a.t_first_slew if a.t_first_slew is not None else 0.0
    sel = state.t >= t0 - 0.5 * a.cfg.control_period_s
    if not np.any(sel):
        raise Skip('no truth sample in pointing')
    lim = a.cfg.wheel_max_momentum_nms
    fig, axes = _new()
    ax = axes[0, 0]
    for j in range(4):
        ax.plot(*_gapped(state.t[sel], state.h_rw[sel, j], a.cfg.control_period_s),
                color=COMPONENT_COLORS[j], lw=0.9, label=r'$h_{rw,%d}$' % (j + 1))
    for s in (1, -1):
        ax.axhline(s * lim, color='k', ls='--', lw=1.2,
                   label=r'$\pm$%.3f N m s limit' % lim if s > 0 else None)
    ax.set_ylim(-1.15 * lim, 1.15 * lim)
    ax.set_xlim(state.t[sel][0], state.t[sel][-1])
    ax.set_xlabel('time t [s]')
    ax.set_ylabel(r'wheel momentum $h_{rw}$ [N m s]')
    ax.set_title('Stored reaction-wheel angular momentum, pointing (%s); peak |h| = %.4f N m s'
                 % (_label(a), a.metrics['peak_wheel_momentum_nms']))
    ax.legend(loc='lower right', bbox_to_anchor=(1.0, 0.12), fontsize=9, ncol=5)
    return _save(fig, path)


def estimation_error(a, path):
    """Estimated-vs-true attitude error [deg] with star-tracker outages and gyro propagation."""
    _need(a, series=('estimation',))
    e = a.series['estimation']
    if not len(e['t']):
        raise Skip('no valid attitude estimate')
    fig, axes = _new(2, 1, figsize=(11, 7), sharex=True,
                     gridspec_kw={'height_ratios': [3, 1]})
    ax = axes[0, 0]
    st_out = a.series.get('star_tracker_invalid', [])
    gyro = a.series.get('gyro_propagation', [])
    _shade(ax, st_out, '#ffc9c9', 'star tracker invalid', alpha=0.8)
    _shade(ax, gyro, '#ffe066', 'gyro propagation (source 2)', alpha=0.6)
    ax.semilogy(e['t'], np.maximum(e['err_deg'], 1e-6), color='0.75', lw=0.3,
                label='every tick')
    width = max(10.0, (e['t'][-1] - e['t'][0]) / ESTIMATION_BINS)
    centre, mean, p95, top = _binned(e['t'], e['err_deg'], width)
    ax.semilogy(centre, top, color='tab:red', lw=0.8, label='max per %.0f s' % width)
    ax.semilogy(centre, p95, color='tab:orange', lw=1.0, label='95th percentile per %.0f s'
                % width)
    ax.semilogy(centre, mean, color='tab:blue', lw=1.5, label='mean per %.0f s' % width)
    _log_limits(ax, e['err_deg'])
    # From the first SLEW on (as the monitor), or every valid estimate in a mission that
    # ends before its slew (the estimator runs from the first star-tracker fix).
    s, since = analysis.summary_stats(a.metrics, 'estimation_error'), 'from the first SLEW'
    if s.get('mean') is None:
        s, since = a.metrics.get('estimation_error_all_deg') or s, 'every valid estimate'
    ax.set_ylabel('rotation angle of A_est A_true^T [deg]')
    if s.get('mean') is None:
        ax.set_title('Attitude estimation error (%s)' % _label(a))
    else:
        ax.set_title('Attitude estimation error (%s, %s): mean %.4f, p95 %.4f, max %.3f deg'
                     % (_label(a), since, s['mean'], s['p95'], s['max']))
    ax.legend(loc='lower right', fontsize=8, ncol=3, framealpha=0.9)
    ax = axes[1, 0]
    st = a.table('star_tracker')
    if st is not None:
        ax.fill_between(st.t, 0, st.valid, step='post', color='tab:green', lw=0,
                        label='star tracker valid')
        ax.set_title('star tracker valid in %.2f %% of the samples, %d gyro-propagation '
                     'interval(s)' % (100 * np.mean(st.valid != 0), len(gyro)),
                     fontsize=9, loc='left')
    else:
        ax.set_title('no /sensors/star_tracker in the bag', fontsize=9, loc='left')
    ax.set_ylim(-0.1, 1.1)
    ax.set_yticks([0, 1])
    ax.set_ylabel('valid [0/1]')
    ax.set_xlabel('time t [s]')
    ax.set_xlim(e['t'][0], e['t'][-1])
    return _save(fig, path)


def mode_timeline(a, path):
    """Mode vs time as a step plot with the mode names on the y axis, eclipses shaded."""
    state, torque = a.table('state'), a.table('torque')
    base = state if state is not None else torque
    if base is None and not a.data.transitions:
        raise Skip('needs /fsw/torque_command or /fsw/mode')
    if base is not None:
        t = base.t
        modes = a.modes_at(base.k)
        early = [tr for tr in a.data.transitions if tr.t < t[0]]
        if early:  # the recorder started late: the latched /fsw/mode knows the start
            t = np.concatenate([[tr.t for tr in early], t])
            modes = np.concatenate([[tr.mode for tr in early], modes])
    else:
        t = np.array([tr.t for tr in a.data.transitions] + [a.t_end])
        modes = np.array([tr.mode for tr in a.data.transitions] + [a.data.transitions[-1].mode])
    fig, axes = _new(figsize=(11, 4.5))
    ax = axes[0, 0]
    ecl = analysis.eclipse_intervals(a)
    _shade(ax, ecl, '0.8', 'eclipse (lit fraction < 0.5)', alpha=0.7)
    known = modes >= 0
    ax.step(t[known], modes[known], where='post', color='tab:blue', lw=1.5, label='mode')
    ax.set_yticks(range(len(names.MODES)))
    ax.set_yticklabels(names.MODES, fontsize=8)
    ax.set_ylim(-0.5, len(names.MODES) - 0.5)
    ax.set_xlim(0, a.t_end)
    ax.set_xlabel('time t [s]')
    ax.set_title('Flight-software mode timeline (%s)%s' % (
        _label(a), '' if state is not None else ': no /sim/state, eclipses not shown'))
    ax.legend(loc='lower right', fontsize=8)
    return _save(fig, path)


def lockstep(a, path):
    """Late/rejected commands and the real-time factor from the truth node's diagnostics."""
    _need(a, series=('lockstep',))
    ls = a.series['lockstep']
    fig, axes = _new(2, 1, figsize=(11, 6.5), sharex=True)
    ax = axes[0, 0]
    ax.step(ls['t'], ls['late'], where='post', color='tab:red', label='late commands')
    ax.step(ls['t'], ls['rejected'], where='post', color='tab:purple', ls='--',
            label='rejected commands')
    ax.set_ylabel('cumulative count [-]')
    top = max(1.0, np.nanmax(ls['late']), np.nanmax(ls['rejected']))
    ax.set_ylim(bottom=-0.5, top=1.2 * top)
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.legend(loc='upper left', fontsize=9)
    ax.set_title('Lockstep diagnostics of the truth node (%s): %s late, %s rejected commands'
                 % (_label(a), ls['late_commands'], ls['rejected_commands']))
    ax = axes[1, 0]
    if len(ls['rtf_interval']):
        ax.plot(ls['rtf_interval_t'], ls['rtf_interval'], color='0.6', lw=0.5,
                label='per diagnostics interval')
    ax.plot(ls['t'], ls['rtf'], color='tab:blue', lw=1.5, label='since the start (cumulative)')
    ax.set_ylabel('real-time factor [sim s / wall s]')
    ax.set_xlabel('sim time t [s]')
    ax.set_ylim(bottom=0)
    ax.legend(loc='upper right', fontsize=9)
    ax.set_title('mean real-time factor %.1f over %.0f s of wall time'
                 % (ls['real_time_factor_mean'] or float('nan'), ls['wall_time_s'] or 0.0),
                 fontsize=9, loc='left')
    return _save(fig, path)


def compare_disturbances(runs, path):
    """Figs. 2 and 3 side by side, common y axis."""
    fig, axes = _new(1, len(runs), figsize=(7 * len(runs), 5.5), sharey=True)
    for ax, a in zip(axes[0], runs):
        try:
            disturbance_accelerations(a, None, ax=ax, title='%s: fig. %s' % (
                _label(a), {'wheels_and_jets': '2', 'jets': '3'}.get(a.config_name, '-')))
        except Skip as e:
            plt.close(fig)
            raise Skip('%s: %s' % (os.path.basename(a.path), e))
    fig.suptitle('Angular acceleration from each disturbance torque during pointing')
    return _save(fig, path)


def _check_each(runs, check):
    for a in runs:
        try:
            check(a)
        except Skip as e:
            raise Skip('%s: %s' % (os.path.basename(a.path), e))


def _mean_p95(s):
    """'mean .. deg, p95 .. deg' of analysis.summary_stats; 'n/a' when it holds none (a run too
    short to finish the slew)."""
    if not s or s.get('mean') is None:
        return 'n/a'
    return 'mean %.3g deg, p95 %.3g deg' % (s['mean'], s['p95'])


def compare_error_angle(runs, path):
    """True error angle of each configuration on one log axis."""
    _check_each(runs, _error_series)
    fig, axes = _new(figsize=(11, 5.5))
    ax = axes[0, 0]
    for a, c in zip(runs, ['tab:red', 'tab:blue', 'tab:green', 'tab:purple']):
        e = _error_series(a)
        s = analysis.summary_stats(a.metrics, 'pointing_error')
        ax.semilogy(*_gapped(e['t'], np.maximum(e['alpha_deg'], 1e-5), a.cfg.control_period_s),
                    color=c, lw=0.6, alpha=0.8,
                    label='%s (after slew: %s)' % (_label(a), _mean_p95(s)))
    _log_limits(ax, *[a.series['error']['alpha_deg'] for a in runs])
    ax.set_xlabel('time t [s]')
    ax.set_ylabel(r'true error angle $\alpha$ [deg]')
    ax.set_title('True pointing error angle: configurations compared')
    ax.legend(loc='upper right', fontsize=9)
    return _save(fig, path)


def compare_propellant(runs, path):
    """Propellant used [g] of each configuration."""
    _check_each(runs, lambda a: _need(a, tables=('state',)))
    fig, axes = _new(figsize=(11, 5.5))
    ax = axes[0, 0]
    for i, (a, c) in enumerate(zip(runs, ['tab:red', 'tab:blue', 'tab:green', 'tab:purple'])):
        state = a.table('state')
        per_orbit = a.metrics.get('propellant_per_orbit_g')
        ax.plot(*_gapped(state.t, state.propellant_used * 1e3, a.cfg.control_period_s),
                color=c, lw=max(1.2, 3.5 - 1.2 * i), alpha=0.8,
                label='%s: %.3f g total, %s g/orbit in pointing' % (
                    _label(a), state.propellant_used[-1] * 1e3,
                    '%.4g' % per_orbit if per_orbit is not None else 'n/a'))
    ax.set_xlabel('time t [s]')
    ax.set_ylabel('propellant used m [g]')
    ax.set_title('Propellant mass used: configurations compared')
    ax.legend(loc='upper left', fontsize=9)
    return _save(fig, path)


def estimation_sigma(a, path):
    """Estimation error per BODY axis against the filter's +-3 sigma (MEKF)."""
    _need(a, series=('estimation_axes',))
    e = a.series['estimation_axes']
    if not len(e['t']) or not np.any(e['sigma_deg'] > 0.0):
        raise Skip('no attitude covariance in the bag (the Wahba estimator has none)')
    fig, axes = _new(3, 1, figsize=(11, 8), sharex=True)
    arcsec = 3600.0
    for i, name in enumerate(('x', 'y (boresight -y)', 'z')):
        ax = axes[i, 0]
        ax.plot(e['t'], e['err_deg'][:, i] * arcsec, color='tab:blue', lw=0.3, label='error')
        ax.plot(e['t'], 3.0 * e['sigma_deg'][:, i] * arcsec, color='tab:red', lw=0.8,
                label='+-3 sigma (filter)')
        ax.plot(e['t'], -3.0 * e['sigma_deg'][:, i] * arcsec, color='tab:red', lw=0.8)
        top = np.percentile(3.5 * e['sigma_deg'][:, i] * arcsec, 99)
        ax.set_ylim(-top, top)
        ax.set_ylabel('axis %s [arcsec]' % name)
        if i == 0:
            ax.legend(loc='upper right', fontsize=8)
    frac = a.metrics.get('estimation_inside_3sigma_fraction')
    axes[0, 0].set_title('Attitude estimation error per BODY axis and the filter\'s 3 sigma '
                         '(%s)%s' % (_label(a), '' if frac is None else
                                     ': %.2f %% inside' % (100 * frac)))
    axes[2, 0].set_xlabel('t [s]')
    return _save(fig, path)


def figure_plan(a):
    """[(file stem, function)] for one bag; report figure numbers depend on the config."""
    wheels = a.config_name == 'wheels_and_jets'
    jets = a.config_name == 'jets'
    plan = [
        ('fig2_disturbance_accelerations' if wheels else 'fig3_disturbance_accelerations'
         if jets else 'disturbance_accelerations', disturbance_accelerations),
        ('fig4_omega_detumbling', lambda a_, p: omega_detumble(a_, p)),
        ('fig5_omega_detumbling_zoom', lambda a_, p: omega_detumble(a_, p, zoom=True)),
        ('fig6_dcm_detumbling', dcm_detumble),
        ('fig7_jet_commands_detumbling', jets_detumble),
        ('fig10_error_angle' if wheels else 'fig8_error_angle' if jets else 'error_angle',
         error_angle),
        ('propellant' if wheels else 'fig9_propellant' if jets else 'propellant', propellant),
    ]
    if not jets:
        plan.append(('fig11_wheel_momenta' if wheels else 'wheel_momenta', wheel_momenta))
    plan += [('estimation_error', estimation_error), ('estimation_sigma', estimation_sigma),
             ('mode_timeline', mode_timeline),
             ('lockstep', lockstep)]
    return plan


COMPARISONS = [('comparison_disturbance_accelerations', compare_disturbances),
               ('comparison_error_angle', compare_error_angle),
               ('comparison_propellant', compare_propellant)]
