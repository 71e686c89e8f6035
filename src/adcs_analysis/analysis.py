"""The metrics and derived series of one mission bag, no plotting: the mission metrics and
the per-tick error angles come from adcs_bag_metrics (the C++ MissionStatistics, the summary
adcs_sim writes, and its error angles), the other series the figures draw and what only a bag
has (its ticks, topics, lockstep, recording) from bagio."""

import csv
import json
import os
import shutil
import subprocess
import tempfile

import numpy as np

import adcs_names as names

from . import bagio
from . import metrics as mx

SOURCE_ROOT = os.path.normpath(
    os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..'))
BAG_METRICS_RELATIVE = os.path.join('lib', 'cubesat_adcs', 'adcs_bag_metrics')

# What each topic (bagio.TOPICS' logical names) is needed for, to name the consequences of a
# missing topic.
NEEDED_FOR = {bagio.TOPICS[k]: v for k, v in (
    ('state', 'figs 4-6, 8-11 (omega, A_ij, error angle, propellant, wheel momenta), '
              'estimation error, eclipse shading, any mission metric'),
    ('disturbances', 'figs 2/3 (disturbance angular accelerations)'),
    ('star_tracker', 'star-tracker availability'),
    ('attitude', 'estimation error figure and metric, gyro-propagation intervals'),
    ('torque', 'actuator configuration, true error angle (figs 8/10), per-tick modes'),
    ('actuators', 'fig 7 (jet commands u_i)'),
    ('mode', 'mode transitions list'),
    ('diagnostics', 'lockstep statistics (late commands, real-time factor)'),
    ('mission_status', 'how the run ended (complete or aborted)'),
    ('recorder', 'how the recording ended (what the recorder wrote and refused)'),
)}


class BagAnalysis(object):
    """Derived series and metrics of one bag.

    Attributes: path, stem, data (bagio.BagData), cfg (config.AnalysisConfig), config_name
    ("wheels_and_jets", "jets" or "unknown"), prefix (file-name prefix), notes (list of
    human-readable remarks), series (name -> dict of arrays for the figures), metrics (dict,
    JSON-serialisable), t_first_slew, t_end, tick_series (the per-tick error angles of
    adcs_bag_metrics, read_series, or None).
    """

    def __init__(self, data, cfg):
        self.data = data
        self.cfg = cfg
        self.path = data.path
        self.stem = os.path.splitext(os.path.basename(data.path))[0]
        self.notes = []
        self.series = {}
        self.metrics = {}
        self.config_name = 'unknown'
        self.prefix = self.stem + '_'
        self.t_first_slew = None
        self.t_end = None
        self.tick_series = None

    def table(self, name):
        """The bagio.Table of a logical topic name, or None."""
        return self.data.tables.get(name)

    def modes_at(self, k):
        """ModeStatus.MODE_* at ticks k (-1 where unknown): per-tick TorqueCommand.mode, else
        the /fsw/mode transitions held until the next one."""
        k = np.asarray(k)
        out = np.full(k.shape, -1.0)
        torque = self.table('torque')
        if torque is not None:
            out = mx.step_lookup(k, torque.k, torque.mode)
        if self.data.transitions:
            kt = np.array([round(tr.t / self.cfg.control_period_s)
                           for tr in self.data.transitions])
            mt = np.array([tr.mode for tr in self.data.transitions], dtype=float)
            from_transitions = mx.step_lookup(k, kt, mt)
            out = np.where(out < 0, from_transitions, out)
        return out.astype(int)


def find_bag_metrics():
    """The adcs_bag_metrics executable: $ADCS_BAG_METRICS, else the devel space next to the
    repository, else the catkin prefixes of $CMAKE_PREFIX_PATH; None if none is built."""
    if os.environ.get('ADCS_BAG_METRICS'):
        return os.environ['ADCS_BAG_METRICS']
    candidates = [os.path.join(SOURCE_ROOT, 'catkin_ws', 'devel', BAG_METRICS_RELATIVE)]
    candidates += [os.path.join(p, BAG_METRICS_RELATIVE)
                   for p in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep) if p]
    for path in candidates:
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    return None


def mission_metrics(path, config_dir):
    """(summary, None, tick series) with the bag's mission metrics as adcs_sim --summary-json
    has them and each scored tick's error angles (read_series), both computed by
    adcs_bag_metrics (MissionStatistics, the C++ error angles), or (None, why not, None)."""
    tool = find_bag_metrics()
    if tool is None:
        return None, 'adcs_bag_metrics not found (build it with `make build`)', None
    tmp = tempfile.mkdtemp(prefix='adcs_analysis_')
    try:
        series_path = os.path.join(tmp, 'series.csv')
        proc = subprocess.run([tool, path, '--config', config_dir, '--series', series_path],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        err = proc.stderr.decode('utf-8', 'replace').strip()
        if proc.returncode != 0:
            return None, 'adcs_bag_metrics failed: %s' % (
                err.splitlines() or ['(no message)'])[-1], None
        return json.loads(proc.stdout.decode()), err or None, read_series(series_path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def read_series(path):
    """adcs_bag_metrics --series CSV -> dict of arrays: k (tick), t [s], mode (number, -1 for a
    name the registry lacks), error_deg and est_error_deg (nan where not defined)."""
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    columns = dict(zip(rows[0], zip(*rows[1:]))) if len(rows) > 1 else {h: () for h in rows[0]}
    return {'k': np.array(columns['tick'], dtype=np.int64),
            't': np.array(columns['t'], dtype=float),
            'mode': np.array([names.mode.numbers.get(m, -1) for m in columns['mode']],
                             dtype=int),
            'error_deg': np.array(columns['error_deg'], dtype=float),
            'est_error_deg': np.array(columns['est_error_deg'], dtype=float)}


def report_reference():
    """(reference, None) with the report's reference numbers, the C++ kReportReference as
    `adcs_bag_metrics --report-reference` writes it ({"detumble_time", "rate_after_fine",
    "propellant_per_orbit"}, strings with their units), or ({}, why not)."""
    tool = find_bag_metrics()
    if tool is None:
        return {}, 'adcs_bag_metrics not found (build it with `make build`)'
    proc = subprocess.run([tool, '--report-reference'], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE)
    if proc.returncode != 0:
        err = proc.stderr.decode('utf-8', 'replace').strip().splitlines() or ['(no message)']
        return {}, 'adcs_bag_metrics --report-reference failed: %s' % err[-1]
    return json.loads(proc.stdout.decode()), None


def analyze(data, cfg, summary=None, summary_note=None, tick_series=None):
    """BagAnalysis of a bagio.BagData with the project config cfg. summary: the bag's mission
    metrics (mission_metrics), which metrics takes as they are; summary_note: why there are
    none, or what adcs_bag_metrics said about the bag; tick_series: its per-tick error angles
    (mission_metrics, read_series), which the error and estimation figures draw."""
    a = BagAnalysis(data, cfg)
    a.tick_series = tick_series
    m = a.metrics
    _topic_notes(a)
    if summary_note:
        a.notes.append(summary_note)
    m.update(summary or {})
    m['bag'] = os.path.abspath(data.path)
    m['bag_size_mb'] = data.size_bytes / 1e6
    m['read_time_s'] = data.read_time_s
    m['messages'] = dict(data.counts)
    m['missing_topics'] = list(data.missing) + sorted(data.unusable)
    _configuration(a)
    _time_line(a)
    _state_series(a)
    _error_series(a)
    _estimation_series(a)
    _sensor_and_lockstep_series(a)
    m['recording'] = recording_verdict(data, m.get('ticks'))
    a.notes += ['INCOMPLETE: %s' % p for p in m['recording']['problems']]
    if m['recording']['refused']:
        a.notes.append('%d message(s) from publishers other than the topic\'s own were refused '
                       'by the recorder (not in the bag): %s' % (
                           sum(m['recording']['refused'].values()),
                           ', '.join('%s %d' % kv for kv in sorted(
                               m['recording']['refused'].items()))))
    m['notes'] = list(a.notes)
    return a


def _topic_notes(a):
    data = a.data
    for topic in data.missing:
        a.notes.append('topic %s is missing: no %s' % (topic, NEEDED_FOR.get(topic, 'use')))
    for topic, why in sorted(data.unusable.items()):
        a.notes.append('topic %s is unusable (%s): no %s' % (topic, why, NEEDED_FOR.get(topic)))
    if bagio.TOPICS['diagnostics'] not in data.missing and not data.has_lockstep:
        a.notes.append('/diagnostics has no lockstep status: no lockstep statistics')
    if a.table('torque') is None and not data.transitions:
        a.notes.append('no mode information (/fsw/torque_command and /fsw/mode both missing): '
                       'the phases are unknown, the detumbling figures show the whole bag')


def _configuration(a):
    """Actuator configuration: what the run was launched with (adcs/metadata), else derived
    from the commands (bags recorded before the metadata existed)."""
    m, torque = a.metrics, a.table('torque')
    if a.data.metadata is not None:
        a.config_name = a.data.metadata['actuators']
        m['seed'] = a.data.metadata['seed']
        m['software_version'] = a.data.metadata['software_version']
    elif torque is not None:
        a.config_name = mx.actuator_config(torque.mode, torque.actuators)
        if not np.any(np.isin(torque.mode, names.POINTING_MODES)):
            a.notes.append('no torque command in a pointing mode: configuration taken as "jets"')
    a.prefix = a.config_name + '_' if a.config_name != 'unknown' else a.prefix
    m['actuator_config'] = a.config_name


def _time_line(a):
    """End of the mission and first SLEW tick (the figures' phases)."""
    data, dt = a.data, a.cfg.control_period_s
    state, torque = a.table('state'), a.table('torque')
    ends = [tb.t[-1] for tb in data.tables.values() if len(tb)]
    a.t_end = float(state.t[-1]) if state is not None and len(state) else (
        float(max(ends)) if ends else None)
    k_ref = state.k if state is not None else (torque.k if torque is not None else None)
    if k_ref is not None:
        modes_ref = a.modes_at(k_ref)
        i = mx.first_index(modes_ref == names.mode.SLEW)
        if i is None:
            i = mx.first_index(np.isin(modes_ref, names.POINTING_MODES))
        a.t_first_slew = None if i is None else float(k_ref[i] * dt)
    elif data.transitions:
        slews = [tr.t for tr in data.transitions if tr.mode in names.POINTING_MODES]
        a.t_first_slew = slews[0] if slews else None
    a.metrics['first_slew_t_s'] = a.t_first_slew
    a.metrics['mode_transitions'] = [
        {'t_s': tr.t, 'mode': mx.mode_name(tr.mode), 'reason': tr.reason}
        for tr in data.transitions]


def _state_series(a):
    state, m, dt = a.table('state'), a.metrics, a.cfg.control_period_s
    if state is None:
        return
    m['ticks'] = mx.tick_coverage(state.k, expected_end_s(a.data, a.t_end), dt)
    m['ticks']['n_gaps'] = len(m['ticks']['gaps'])
    w_deg = np.degrees(np.linalg.norm(state.omega_BN_B, axis=1))
    a.series['state'] = {'t': state.t, 'omega_norm_deg': w_deg, 'mode': a.modes_at(state.k)}
    if state.t[0] > 10 * dt:
        a.notes.append('the bag starts at t = %.1f s: the first %d ticks are missing'
                       % (state.t[0], int(round(state.t[0] / dt))))
    if a.t_first_slew is None and (a.table('torque') is not None or a.data.transitions):
        a.notes.append('no SLEW tick: no pointing metrics')
    m['peak_wheel_momentum_per_wheel_nms'] = [float(x)
                                              for x in np.max(np.abs(state.h_rw), axis=0)]
    m['wheel_momentum_limit_nms'] = a.cfg.wheel_max_momentum_nms
    m['eclipse_fraction'] = float(np.mean(state.lit_fraction < 0.5))


def _error_series(a):
    """True error angle for the figures where a target is set: adcs_bag_metrics' (the C++
    error angle of A_BN_truth A_TN^T), with the command's mode and the flight software's own
    estimate of it (TorqueCommand.error_angle)."""
    s, torque = a.tick_series, a.table('torque')
    if s is None or torque is None:
        return
    has_target = np.isfinite(s['error_deg'])  # the tick's command is in the bag, with a target
    _, i_s, i_c = mx.join(s['k'][has_target], torque.k)
    a.series['error'] = {'t': s['t'][has_target][i_s],
                         'alpha_deg': s['error_deg'][has_target][i_s],
                         'mode': torque.mode[i_c].astype(int),
                         'alpha_est_deg': np.degrees(torque.error_angle[i_c])}


def _estimation_series(a):
    """Estimation error where the estimate is valid: adcs_bag_metrics' (the C++ error angle of
    A_est A_true^T); and per BODY axis as the MEKF defines it (A_true = exp(-[e x]) A_est),
    with the filter's own 1-sigma (zero for the Wahba estimator)."""
    s, state, att, m = a.tick_series, a.table('state'), a.table('attitude'), a.metrics
    if state is None or att is None:
        return
    if s is not None:
        valid = np.isfinite(s['est_error_deg'])
        a.series['estimation'] = {'t': s['t'][valid], 'err_deg': s['est_error_deg'][valid]}
        # Every valid estimate (the summary's estimation_error_* count from the first SLEW on).
        m['estimation_error_all_deg'] = mx.stats(s['est_error_deg'][valid])
    _, i_s, i_a = mx.join(state.k, att.k)
    valid = att.attitude_valid[i_a] != 0
    M = np.einsum('nij,nkj->nik', state.A_BN[i_s], att.A_BN[i_a])
    axis = -0.5 * np.stack([M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0],
                            M[:, 1, 0] - M[:, 0, 1]], axis=1)
    cov = att.attitude_covariance[i_a]
    sigma = np.sqrt(np.maximum(np.stack([cov[:, 0, 0], cov[:, 1, 1], cov[:, 2, 2]], axis=1),
                               0.0))
    a.series['estimation_axes'] = {'t': state.t[i_s][valid], 'err_deg': np.degrees(axis[valid]),
                                   'sigma_deg': np.degrees(sigma[valid])}
    if np.any(sigma[valid] > 0.0):
        inside = np.abs(axis[valid]) <= 3.0 * sigma[valid]
        m['estimation_inside_3sigma_fraction'] = float(np.mean(inside))


def _sensor_and_lockstep_series(a):
    m, dt = a.metrics, a.cfg.control_period_s
    att = a.table('attitude')
    if att is not None:
        gyro = att.source == mx.SOURCE_GYRO_PROPAGATION
        a.series['gyro_propagation'] = mx.intervals(att.t, gyro, dt)
        m['gyro_propagation_fraction'] = mx.availability(att.t, gyro)
        m['gyro_propagation_intervals'] = len(a.series['gyro_propagation'])
    st = a.table('star_tracker')
    if st is not None:
        a.series['star_tracker_invalid'] = mx.intervals(st.t, st.valid == 0, dt)
    lock = a.table('lockstep')
    m['lockstep'] = None
    if lock is not None:
        sim_t = np.where(np.isfinite(lock.tick), lock.tick * dt, lock.t)
        ls = mx.lockstep_stats(sim_t, lock.late_commands, lock.rejected_commands,
                               lock.real_time_factor)
        a.series['lockstep'] = dict(ls, t=sim_t, late=lock.late_commands,
                                    rejected=lock.rejected_commands,
                                    rtf=lock.real_time_factor)
        m['lockstep'] = dict((k, v) for k, v in ls.items() if not k.startswith('rtf_interval'))
        m['lockstep']['samples'] = len(lock)
    dist = a.table('disturbances')
    if dist is not None:
        I = a.cfg.inertia_kgm2
        a.series['disturbances'] = dict(
            (name, mx.omega_dot_norm(dist[name], I))
            for name in ('gravity_gradient', 'drag', 'magnetic', 'srp'))
        a.series['disturbances']['t'] = dist.t


def summary_stats(metrics, stem):
    """{'mean', 'p95', 'max'} of the summary's <stem>_mean_deg, _p95_deg, _max_deg (None
    entries where the summary has none)."""
    return dict((q, metrics.get('%s_%s_deg' % (stem, q))) for q in ('mean', 'p95', 'max'))


def expected_end_s(data, t_last):
    """Sim time of the run's final tick: the configured duration (adcs/metadata), else (bags
    without metadata) the bag's last truth tick."""
    return data.metadata['duration'] if data.metadata is not None else t_last


def recording_verdict(data, ticks):
    """Whether the bag holds the whole run, and why not: dict complete, problems (one line
    each), refused (topic -> messages the recorder refused), recorder_state."""
    problems = []
    if ticks is None:
        problems.append('no truth state (/sim/state) in the bag')
    elif ticks['ticks_missing']:
        problems.append('%d of %d truth ticks missing (expected from the %s)' % (
            ticks['ticks_missing'], ticks['ticks_expected'],
            'configured duration' if data.metadata is not None else 'last tick in the bag'))
    status, rec = data.mission_status, data.recorder
    if status is not None and status['state'] == bagio.MISSION_ABORTED:
        problems.append('the mission aborted at tick %d: %s' % (status['ticks_done'],
                                                                 status['reason']))
    refused = {}
    if rec is None:
        if data.metadata is not None:  # recorded by a mission_recorder that writes one
            problems.append('the bag has no final recorder status: the recording did not end '
                            'normally')
    else:
        if rec['state'] == bagio.RECORDER_FAILED:
            problems.append('the recording failed: %s' % rec['reason'])
        refused = dict((t, int(n)) for t, n in zip(rec['topics'], rec['refused']) if n)
    return {'complete': not problems, 'problems': problems, 'refused': refused,
            'recorder_state': None if rec is None else int(rec['state'])}


def eclipse_intervals(a):
    """[(t0, t1)] with TruthState.lit_fraction < 0.5, or [] without the state topic."""
    state = a.table('state')
    if state is None:
        return []
    return mx.intervals(state.t, state.lit_fraction < 0.5, a.cfg.control_period_s)

