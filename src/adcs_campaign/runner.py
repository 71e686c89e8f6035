"""One run: on a worker, execute adcs_sim in a generated configuration directory; in the
driver, turn its outputs into a database row.

`execute(task, base_files)` runs on whichever engine's worker (a thread of the embedded pool
or a Dask worker, possibly on another host): its configuration directory is the base
configuration (written once per worker thread into a scratch "slot") plus the run's
overrides file (rewritten per run); it runs adcs_sim with the run's seed under a time limit
and returns the raw outputs (summary JSON text, --config-out JSON text, adcs_sim's log,
wall times, host, the SHA-256 of the adcs_sim it ran). Nothing there depends on worker
state.

`evaluate(...)` (driver side, pure) checks what came back: exit status, every metric the
requirements need present and finite, every dispersed leaf used by the truth exactly as
generated (read back from the plant view of --config-out), the flight software's view still
nominal, the same adcs_sim build; any failure makes the row FAILED with its error text and
its kind in `failure` (FAILURE_KINDS).
"""

import atexit
import hashlib
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

import yaml

import adcs_names as names

from .baseconfig import OVERRIDES_FILE
from . import faults
from .dispersions import suffixes

LOG_HEAD_CHARS, LOG_TAIL_CHARS = 12000, 4000  # of adcs_sim's stderr, kept in run_blobs
SETPRIV = '/usr/bin/setpriv'  # util-linux: the group leader dies with its parent (--pdeathsig)
# The leader of the process group of this process's adcs_sim runs: when the thread that
# started it dies (the driver or Dask worker killed, even by SIGKILL), setpriv's pdeathsig
# sends it TERM and it kills the whole group, so no run outlives its driver. One exec per
# process instead of a setpriv per run (which costs ~10 ms, 2 % of a one-orbit run here).
GROUP_LEADER = ['/bin/sh', '-c',
                'trap "kill -KILL 0" TERM; while :; do sleep 86400 & wait $!; done']
# adcs_sim ended by one of these while we did not time it out: the campaign was interrupted,
# not a result: the run is not stored.
INTERRUPT_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
# The kinds of a FAILED row. The first three are results of the mission (deterministic for
# the run's inputs; a requirement counts such a run as violating), the last is not a result.
RUN, METRICS, TIMEOUT, ENGINE = 'run', 'metrics', 'timeout', 'engine'
FAILURE_KINDS = {
    RUN: 'no trustworthy metrics: adcs_sim crashed or refused the configuration, or a check '
         'of what it used failed',
    METRICS: 'the run is sound but a required metric is missing or not finite (e.g. it never '
             'reached SUN_POINTING): its other metrics still count',
    TIMEOUT: 'adcs_sim was still running at the run limit (a wall-clock verdict: it depends '
             'on the machine\'s load as much as on the run)',
    ENGINE: 'the run did not run: the engine failed (a Dask worker that cannot import '
            'adcs_campaign or start adcs_sim, a worker lost for good, the scheduler gone, a '
            'host with another adcs_sim build); not counted by any requirement',
}
RETRIED = (ENGINE, TIMEOUT)  # what `run --resume` runs again
_sha_cache = {}
_sha_lock = threading.Lock()
_live = set()  # running adcs_sim processes of this process (killed on interrupt)
_live_lock = threading.Lock()
_stopping = threading.Event()


def file_sha256(path):
    """SHA-256 of a file, cached per (path, size, mtime) in this process."""
    st = os.stat(path)
    key = (path, st.st_size, st.st_mtime_ns)
    with _sha_lock:
        if key in _sha_cache:
            return _sha_cache[key]
    h = hashlib.sha256()
    with open(path, 'rb') as f:
        for block in iter(lambda: f.read(1 << 20), b''):
            h.update(block)
    with _sha_lock:
        _sha_cache[key] = h.hexdigest()
    return _sha_cache[key]


_DUMPER = getattr(yaml, 'CSafeDumper', yaml.SafeDumper)


def overrides_yaml(run_inputs):
    """The overrides file's text (floats as Python repr: exact round trip)."""
    doc = run_inputs.overrides_document()
    header = '# adcs_campaign run %d (seed %d): plant-only dispersions under plant:\n' % (
        run_inputs.run_id, run_inputs.seed)
    # libyaml's emitter where there is one: the same text (checked on 100 runs), 3x faster.
    return header + (yaml.dump(doc, Dumper=_DUMPER, default_flow_style=None, sort_keys=True,
                               width=100) if doc else '{}\n')


def make_task(run_id, seed, overrides_text, mission, adcs_sim, timeout_s, csv=None,
              scratch=None):
    """What a worker needs for one run (plain data: it travels to Dask workers). scratch:
    the parent of the run's temporary directory (None: the worker's temp directory)."""
    return {'run_id': run_id, 'seed': seed, 'overrides_yaml': overrides_text,
            'duration_s': mission.get('duration_s'), 'actuators': mission['actuators'],
            'estimator': mission.get('estimator'), 'adcs_sim': adcs_sim,
            'timeout_s': timeout_s, 'csv': csv, 'scratch': scratch}


def command(task, config_dir, summary, config_out):
    cmd = [task['adcs_sim'], '--config', config_dir, '--seed', str(task['seed']),
           '--actuators', task['actuators'], '--summary-json', summary,
           '--config-out', config_out]  # not --quiet: the log keeps the mode transitions
    if task.get('duration_s'):
        cmd += ['--duration', repr(float(task['duration_s']))]
    if task.get('estimator'):
        cmd += ['--estimator', task['estimator']]
    if task.get('csv'):
        cmd += ['--out', task['csv']]
        if task.get('out_every'):
            cmd += ['--out-every', repr(float(task['out_every']))]
    return cmd


_leader = None
_leader_lock = threading.Lock()


def process_group():
    """The pid of this process's run group leader (started on first use), or None where
    setpriv or Popen(process_group=) (Python 3.11) is missing: runs then are plain children.
    Call it first from a long-lived thread (the driver's main thread, a Dask worker thread):
    the leader ends its group when that thread ends."""
    global _leader
    if sys.version_info < (3, 11) or not os.path.exists(SETPRIV):
        return None
    with _leader_lock:
        if _leader is None or _leader.poll() is not None:
            _leader = subprocess.Popen([SETPRIV, '--pdeathsig', 'TERM', '--'] + GROUP_LEADER,
                                       process_group=0, stdin=subprocess.DEVNULL,
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return _leader.pid


def _write_base(base_files, directory):
    for name, data in base_files.items():
        path = os.path.join(directory, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'wb') as f:
            f.write(data)


def write_config(base_files, overrides_text, directory):
    """A run's configuration directory: the base files plus the overrides file."""
    _write_base(base_files, directory)
    with open(os.path.join(directory, OVERRIDES_FILE), 'w') as f:
        f.write(overrides_text)


def _read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return None


class _Slot(object):
    """A worker thread's run directory: config/ holds the base configuration, written once;
    each run rewrites only the overrides file. adcs_sim rewrites both outputs on success (the
    configuration before it simulates, the summary at the end), and they are read only after
    a successful exit, so a previous run's files are never taken for this run's."""

    def __init__(self, root, base_files):
        os.makedirs(root, exist_ok=True)
        self.dir = tempfile.mkdtemp(prefix='adcs_slot_', dir=root)
        atexit.register(shutil.rmtree, self.dir, True)
        self.config = os.path.join(self.dir, 'config')
        _write_base(base_files, self.config)
        self.summary = os.path.join(self.dir, 'summary.json')
        self.config_out = os.path.join(self.dir, 'config.json')

    def prepare(self, overrides_text):
        with open(os.path.join(self.config, OVERRIDES_FILE), 'w') as f:
            f.write(overrides_text)


_slots = threading.local()


def _scratch_root(task):
    """Where this run's slot lives: the task's scratch directory (the driver's DIR/.scratch),
    else, on a Dask worker, the worker's own directory (Dask removes it when the worker
    closes, and purges the one of a killed worker), else the temp directory."""
    if task.get('scratch'):
        return task['scratch']
    if 'distributed' in sys.modules:
        try:
            return sys.modules['distributed'].get_worker().local_directory
        except ValueError:  # not in a Dask worker
            pass
    return tempfile.gettempdir()


def _slot(task, base_files):
    """This thread's slot for the task's scratch root and base configuration."""
    h = hashlib.sha256()
    for name in sorted(base_files):
        h.update(name.encode() + b'\0' + base_files[name])
    key = (_scratch_root(task), h.hexdigest())
    slots = _slots.__dict__.setdefault('slots', {})
    slot = slots.get(key)
    if slot is None or not os.path.isdir(slot.config):
        slot = slots[key] = _Slot(key[0], base_files)
    return slot


def local_adcs_sim(path):
    """The adcs_sim this host runs for the driver's `path`: that path where it exists, else
    $ADCS_SIM (scripts/adcs_dask_worker sets it to its checkout's build); the driver
    compares the SHA-256 either way."""
    if not os.path.exists(path) and os.environ.get('ADCS_SIM'):
        return os.environ['ADCS_SIM']
    return path


def engine_outcome(run_id, reason, host=None):
    """The outcome of a run the engine could not run (see evaluate)."""
    return {'run_id': run_id, 'error': reason, 'engine': True, 'host': host}


def execute(task, base_files):
    """Run adcs_sim for one task; returns the raw outcome (never raises for a bad run)."""
    t0 = time.monotonic()
    out = {'run_id': task['run_id'], 'host': socket.gethostname(), 'error': None,
           'returncode': None, 'summary_json': None, 'config_out_json': None, 'log': '',
           'sim_wall_s': None, 'adcs_sim_sha256': None}
    sim = local_adcs_sim(task['adcs_sim'])
    try:
        out['adcs_sim_sha256'] = file_sha256(sim)
        slot = _slot(task, base_files)
        slot.prepare(task['overrides_yaml'])
        _run_process(command(dict(task, adcs_sim=sim), slot.config, slot.summary,
                             slot.config_out), task['timeout_s'], out)
        if out['returncode'] == 0 and out['error'] is None:
            out['summary_json'] = _read(slot.summary)
            out['config_out_json'] = _read(slot.config_out)
    except OSError as e:  # this host cannot run it: not a result of the run
        out.update(engine_outcome(task['run_id'], 'host %s cannot run %s: %s'
                                  % (out['host'], sim, e), out['host']))
    out['task_wall_s'] = time.monotonic() - t0
    return out


def start_engine():
    """Called by an engine in its driver's main thread: clears an earlier interrupt and
    starts the run group leader from this long-lived thread."""
    _stopping.clear()
    process_group()


def kill_running():
    """Stop every adcs_sim this process runs (the driver was interrupted)."""
    _stopping.set()
    with _live_lock:
        for proc in list(_live):
            proc.kill()


def _run_process(cmd, timeout_s, out):
    t0 = time.monotonic()
    if _stopping.is_set():
        out['interrupted'] = True
        return
    group = process_group()
    extra = {'process_group': group} if group else {}
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, **extra)
    with _live_lock:
        _live.add(proc)
    try:
        _, err = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        out['error'] = 'timed out: adcs_sim still running after the run limit of %.1f s' % (
            timeout_s)
        out['timeout'] = True
    finally:
        with _live_lock:
            _live.discard(proc)
    out['sim_wall_s'] = time.monotonic() - t0
    if out['error'] is None and (_stopping.is_set() or -proc.returncode in INTERRUPT_SIGNALS):
        out['interrupted'] = True
    out['returncode'] = proc.returncode
    log = err.decode('utf-8', 'replace')
    if len(log) > LOG_HEAD_CHARS + LOG_TAIL_CHARS:
        log = log[:LOG_HEAD_CHARS] + '\n[...]\n' + log[-LOG_TAIL_CHARS:]
    out['log'] = log
    if out['error'] is None and proc.returncode != 0:
        lines = [l for l in out['log'].splitlines() if l.strip()]
        out['error'] = 'adcs_sim exit status %d: %s' % (
            proc.returncode, lines[-1] if lines else '(no message)')


# -- driver side --

def column(prefix, key, n):
    """Column names of a config leaf with n entries (n = 1 for a scalar)."""
    stem = prefix + key.replace('/', '__')
    return [stem + s for s in suffixes(n)]


def flatten_value(prefix, key, value):
    if isinstance(value, list):
        return dict(zip(column(prefix, key, len(value)), value))
    return {column(prefix, key, 1)[0]: value}


def _same(a, b):
    """Exact equality of config values (numbers compared as floats, lists entrywise)."""
    if isinstance(a, list) or isinstance(b, list):
        return (isinstance(a, list) and isinstance(b, list) and len(a) == len(b)
                and all(_same(x, y) for x, y in zip(a, b)))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not (
            isinstance(a, bool) or isinstance(b, bool)):
        return float(a) == float(b)
    return a == b


def metrics_of(summary):
    """The scalar metrics of a summary (lists such as days are kept in the blob only)."""
    out = {}
    for k, v in summary.items():
        if isinstance(v, bool):
            out[k] = float(v)
        elif isinstance(v, (int, float)) or v is None:
            out[k] = None if v is None else float(v)
    return out


def check_applied(run_inputs, base, config):
    """Error text if a dispersed leaf is not what the truth used, or the flight software's
    view changed; None when every leaf is as generated."""
    plant, onboard = config.get('plant', {}), config.get('onboard', {})
    expected_onboard = {k: base.onboard.get(k) for k in run_inputs.plant}
    expected_onboard.update(run_inputs.both)
    checks = [('plant', plant, dict(run_inputs.plant, **run_inputs.both)),
              ('onboard', onboard, expected_onboard),
              ('plant', plant, {'mission/seed': run_inputs.seed})]
    for side, view, expected in checks:
        for key, value in expected.items():
            if key not in view:
                return 'dispersion not applied: %s view has no %s' % (side, key)
            if not _same(view[key], value):
                return 'dispersion not applied: %s view %s = %r, expected %r' % (
                    side, key, view[key], value)
    return None


def _engine_error(raw, expected_sha):
    """Why the outcome is not a result of the run (ENGINE), or None."""
    if raw.get('engine'):
        return raw['error']
    if raw.get('adcs_sim_sha256') and raw['adcs_sim_sha256'] != expected_sha:
        return ('host %s ran a different adcs_sim build (sha256 %s, campaign %s)'
                % (raw.get('host'), raw['adcs_sim_sha256'][:12], expected_sha[:12]))
    return None


def evaluate(raw, run_inputs, base, required_metrics, expected_sha):
    """(row, blobs) for the database from a worker's outcome."""
    row = {'run_id': run_inputs.run_id, 'seed': run_inputs.seed, 'status': 'OK',
           'error': None, 'failure': None, 'wall_s': raw.get('task_wall_s'),
           'sim_wall_s': raw.get('sim_wall_s'), 'host': raw.get('host')}
    row.update(run_inputs.inputs)
    blobs = {'overrides_yaml': None, 'summary_json': raw.get('summary_json'),
             'config_out_json': raw.get('config_out_json'), 'log': raw.get('log')}
    engine = _engine_error(raw, expected_sha)
    if engine:  # no metrics kept: they are not this campaign's
        row.update(status='FAILED', failure=ENGINE, error=engine)
        return row, blobs
    errors = [raw['error']] if raw.get('error') else []
    config = _parse_json(raw.get('config_out_json'), 'config-out', errors)
    if config is not None:
        for key in list(run_inputs.plant) + list(run_inputs.both) + ['mission/seed']:
            if key in config.get('plant', {}):
                row.update(flatten_value('used_', key, config['plant'][key]))
        if not errors:
            msg = check_applied(run_inputs, base, config)
            if msg:
                errors.append(msg)
    summary = _parse_json(raw.get('summary_json'), 'summary', errors)
    if summary is not None:
        row.update(metrics_of(summary))
        h_max = (config or {}).get('plant', {}).get('actuators/wheels/max_momentum_nms')
        peak = row.get('peak_wheel_momentum_nms')
        if h_max and peak is not None:
            row['peak_wheel_momentum_fraction'] = peak / float(h_max)
        row['final_mode'] = summary.get('final_mode')
        row['final_mode_reason'] = summary.get('final_mode_reason')
        row.update(faults.outcome(row, summary.get('fault_declarations') or [],
                                  row.get('orbit_period_s') or 0.0))
        if not errors:
            errors += _missing_metrics(row, required_metrics)
            if errors:
                row['failure'] = METRICS
                errors += _safe_entries(summary)
    if errors:
        row['status'], row['error'] = 'FAILED', '; '.join(errors)
        row['failure'] = row['failure'] or (TIMEOUT if raw.get('timeout') else RUN)
    return row, blobs


def _parse_json(text, what, errors):
    if text is None:
        if not errors:
            errors.append('adcs_sim wrote no %s file' % what)
        return None
    try:
        return json.loads(text)
    except ValueError as e:
        errors.append('unreadable %s JSON: %s' % (what, e))
        return None


def _modes_visited(row):
    return ', '.join('%s %.0f s' % (k[:-len('_time_s')], row[k]) for k in sorted(row)
                     if k.endswith('_time_s') and k[:-len('_time_s')].isupper() and row[k])


def _safe_entries(summary):
    """Why a run never pointed, from its summary: its entries into SAFE and, when it ended
    there, the reason of its last transition."""
    if not summary.get('safe_entries'):
        return []
    safe = names.MODES[names.mode.SAFE]
    out = ['%s entered %d time(s), first at t = %.1f s' % (
        safe, summary['safe_entries'], summary.get('first_safe_entry_s') or 0.0)]
    if summary.get('final_mode') == safe and summary.get('final_mode_reason'):
        out.append('final mode %s: %s' % (safe, summary['final_mode_reason']))
    return out


def _missing_metrics(row, required):
    out, missing = [], []
    for m in required:
        if isinstance(m, tuple):  # required of the runs that injected that fault kind only
            if row.get('in_fault_kind') != m[1]:
                continue
            m = m[0]
        v = row.get(m)
        if v is None:
            missing.append(m)
        elif not math.isfinite(v):
            out.append('metric %s is not finite (%r)' % (m, v))
    if missing:
        out.insert(0, 'metric%s %s missing or null: the run never produced %s (modes: %s)' % (
            's' if len(missing) > 1 else '', ', '.join(missing),
            'them' if len(missing) > 1 else 'it', _modes_visited(row) or 'none'))
    return out
