"""The driver: start or resume a campaign, store every run as it finishes, rerun one run.

A campaign lives in one directory DIR: campaign.sqlite (spec, base configuration snapshot,
one row per run; see storage.py), report.md, summary.json and the figures. `report` and
`rerun` need only DIR.

Runs the engine could not run (FAILED, kind `engine`: see runner.FAILURE_KINDS) are stored
with the reason, counted by no requirement, and make `run` raise EngineFailure (exit 3) once
the report is written. `--resume` runs again the runs of the kinds in runner.RETRIED: those
that did not run, and those that timed out (a wall-clock verdict that depends on the load of
the machine). The other FAILED runs are results of their inputs (adcs_sim is deterministic:
a refused configuration or a crash comes back the same) and are kept.
"""

import collections
import json
import os
import shutil
import sys
import tempfile
import time

import yaml

from . import dispersions
from . import paths
from . import runner
from . import spec as spec_mod
from .engines import ENGINE_WAIT_S, make_engine
from .errors import CampaignError, EngineFailure, SpecError
from .progress import Progress
from .storage import Store, DB_NAME

CALIBRATION_S = 600.0  # simulated seconds of the nominal run that sizes the run timeout
TIMEOUT_FACTOR = 10.0
MIN_TIMEOUT_S = 30.0
SCRATCH = '.scratch'


def _log(msg):
    sys.stderr.write('adcs_campaign: %s\n' % msg)
    sys.stderr.flush()


# -- opening the directory --

def _open_store(out_dir, spec, sim, sim_sha, resume, log):
    exists = os.path.exists(os.path.join(out_dir, DB_NAME))
    if exists and not resume:
        raise CampaignError('--out %s holds a campaign already: add --resume to continue it, '
                            'or choose a new directory' % out_dir)
    if not exists:
        if spec is None:
            raise CampaignError('--resume: no campaign in %s and no --spec to start one'
                                % out_dir)
        os.makedirs(out_dir, exist_ok=True)
        store = Store(out_dir, create=True)
        store.save_base(spec.base)
        store.set_meta(spec=spec.to_json(), spec_yaml=spec.text, adcs_sim=sim,
                       adcs_sim_sha256=sim_sha, base_config_sha256=spec.base.sha256,
                       created_utc=time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime()))
        return store, spec
    store = Store(out_dir)
    stored = spec_mod.from_stored(store.meta('spec'), store.load_base())
    if spec is not None and spec.to_json() != stored.to_json():
        raise CampaignError('--resume: %s differs from the spec the campaign in %s started '
                            'with; resume without --spec or start a new directory'
                            % ('--spec', out_dir))
    if spec is not None and spec.base.sha256 != stored.base.sha256:
        log('note: %s changed since the campaign started; it keeps its stored snapshot'
            % spec.mission['config_dir'])
    if store.meta('adcs_sim_sha256') != sim_sha:
        raise CampaignError('--resume: %s is not the adcs_sim build the campaign started with '
                            '(sha256 %s, stored %s): the runs would mix builds'
                            % (sim, sim_sha[:12], store.meta('adcs_sim_sha256')[:12]))
    return store, stored


def _scratch(out_dir):
    return os.path.join(os.path.abspath(out_dir), SCRATCH)


# -- the run timeout --

def _calibrate(spec, sim, log):
    """10 x the wall time of the nominal configuration (measured on a short run)."""
    d = spec.mission['duration_s']
    probe = min(d, CALIBRATION_S) if d else CALIBRATION_S
    mission = dict(spec.mission, duration_s=probe)
    nominal = dispersions.RunInputs(0, 1)
    scratch = tempfile.mkdtemp(prefix='adcs_campaign_nominal_')
    task = runner.make_task(0, 1, runner.overrides_yaml(nominal), mission, sim, 600.0,
                            scratch=scratch)
    try:
        raw = runner.execute(task, spec.base.files)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    if raw['error']:
        raise CampaignError('the nominal configuration does not run: %s' % raw['error'])
    summary = json.loads(raw['summary_json'])
    full = d or _default_duration(spec.base.plant, summary.get('orbit_period_s') or 0.0)
    estimate = raw['sim_wall_s'] * full / probe
    timeout = max(MIN_TIMEOUT_S, TIMEOUT_FACTOR * estimate)
    log('nominal run: %.0f sim-s in %.2f s wall; a %.0f s run takes about %.1f s; run '
        'timeout %.0f s' % (probe, raw['sim_wall_s'], full, estimate, timeout))
    return timeout, estimate


def _default_duration(plant, period):
    if float(plant.get('mission/duration_s', 0)) > 0:
        return float(plant['mission/duration_s'])
    return (float(plant['mission/default_duration/detumble_s'])
            + float(plant['mission/default_duration/orbits']) * period)


# -- running --

def _prepare(spec, ids, sim, timeout, store, scratch, progress):
    """(tasks, inputs by id); a run whose inputs cannot be drawn is stored FAILED at once."""
    tasks, inputs = [], {}
    for i in ids:
        try:
            run = spec.sample(i)
        except SpecError as e:
            store.add_run({'run_id': i, 'seed': dispersions.run_seed(spec.seed, i),
                           'status': 'FAILED', 'failure': runner.RUN, 'error': str(e)}, {})
            progress.update(failed=True)
            continue
        text = runner.overrides_yaml(run)
        inputs[i] = (run, text)
        tasks.append(runner.make_task(i, run.seed, text, spec.mission, sim, timeout,
                                      scratch=scratch))
    return tasks, inputs


def run_campaign(spec_path, runs, out_dir, workers=None, cluster=None, scheduler=None,
                 resume=False, adcs_sim=None, run_timeout=None, report=True, quiet=False,
                 engine_wait=ENGINE_WAIT_S, log=_log):
    """Run (or resume) a campaign; returns the summary of the report (or None). Raises
    EngineFailure, after the report, if some of the runs 1..runs did not run."""
    if runs is None or runs < 1:
        raise CampaignError('--runs: must be a positive integer, got %r' % (runs,))
    spec = spec_mod.load(spec_path) if spec_path else None
    sim = paths.find_adcs_sim(adcs_sim)
    sim_sha = runner.file_sha256(sim)
    new = not os.path.exists(os.path.join(out_dir, DB_NAME))
    timeout, estimate = run_timeout or (spec and spec.run_timeout_s), None
    if new and spec is not None and not timeout:
        # Before anything is created: a broken base configuration stops here.
        timeout, estimate = _calibrate(spec, sim, log)
    store, spec = _open_store(out_dir, spec, sim, sim_sha, resume, log)
    try:
        timeout = timeout or store.meta('run_timeout_s')
        if estimate:
            store.set_meta(run_estimate_s=estimate)
        store.set_meta(run_timeout_s=timeout,
                       runs_requested=max(runs, store.meta('runs_requested', 0)))
        engine_opts = dict(workers=workers, cluster=cluster, scheduler=scheduler,
                           engine_wait=engine_wait, log=log)
        _execute(spec, store, runs, sim, sim_sha, timeout, engine_opts, quiet, log, out_dir)
        not_run = [r for r in store.rows() if r['run_id'] <= runs
                   and r['failure'] == runner.ENGINE]
    finally:
        store.close()
    summary = None
    if report:
        from . import report as report_mod
        summary = report_mod.write_report(out_dir, log=log)
    if not_run:
        raise EngineFailure(not_run_text(not_run, runs, out_dir))
    return summary


def not_run_text(not_run, runs, out_dir):
    """The console's account of the runs that did not run, with their reasons."""
    reasons = collections.Counter(r['error'] for r in not_run).most_common()
    text = '; '.join('%s (%d run%s)' % (e, n, 's' if n > 1 else '') for e, n in reasons[:2])
    if len(reasons) > 2:
        text += '; and %d other reasons (report.md)' % (len(reasons) - 2)
    return ('%d of %d runs did not run: engine failure: %s. No requirement counts them; the '
            'verdicts are over the %d runs that ran. Fix the engine, then `adcs_campaign run '
            '--out %s --runs %d --resume` runs them' % (len(not_run), runs, text,
                                                        runs - len(not_run), out_dir, runs))


def _to_run(store, runs, log):
    """(the stored statuses of 1..runs that stay, the ids to run): stored runs stay, except
    those of the kinds runner.RETRIED."""
    rows = [r for r in store.rows() if r['run_id'] <= runs]
    kept = {r['run_id']: r['status'] for r in rows if r['failure'] not in runner.RETRIED}
    retried = collections.Counter(r['failure'] for r in rows if r['failure'] in runner.RETRIED)
    if retried:
        log('running again %d FAILED runs: %s' % (sum(retried.values()), ', '.join(
            '%d %s' % (n, {runner.ENGINE: 'did not run (engine failure)',
                           runner.TIMEOUT: 'timed out'}[k]) for k, n in sorted(retried.items()))))
    return kept, [i for i in range(1, runs + 1) if i not in kept]


def _execute(spec, store, runs, sim, sim_sha, timeout, engine_opts, quiet, log, out_dir):
    """Run the runs 1..runs not stored yet (or to be run again), storing each as it
    finishes."""
    done, todo = _to_run(store, runs, log)
    progress = Progress(runs, len(done), sum(s != 'OK' for s in done.values()), quiet=quiet)
    if not todo:
        log('all %d runs are stored; nothing to run' % runs)
        return
    # The runs' temporary directories: DIR/.scratch on this host (cleared first: a killed
    # session leaves its runs' directories); on a remote cluster each Dask worker's own
    # directory (runner._scratch_root).
    scratch = None if engine_opts['scheduler'] else _scratch(out_dir)
    if scratch:
        shutil.rmtree(scratch, ignore_errors=True)
    engine = make_engine(scratch=scratch, **engine_opts)
    engine_text = engine.describe()
    log('campaign %r (seed %d): %d runs to go of %d, %s; adcs_sim %s'
        % (spec.name, spec.seed, len(todo), runs, engine_text, sim))
    t0, finished, clean = time.monotonic(), [0], False
    try:
        tasks, inputs = _prepare(spec, todo, sim, timeout, store, scratch, progress)
        _store_results(engine.run(tasks, spec.base.files), inputs, spec, store, sim_sha,
                       progress, finished)
        clean = True
        engine_text = engine.describe()  # with the workers that joined meanwhile
    except KeyboardInterrupt:
        progress.finish()
        log('interrupted: %d runs stored; continue with: adcs_campaign run --out %s --runs %d '
            '--resume' % (len(done) + finished[0], out_dir, runs))
        raise
    finally:
        engine.close(interrupted=not clean)  # on any exception: stop the running runs
        if scratch:
            shutil.rmtree(scratch, ignore_errors=True)
    wall = time.monotonic() - t0
    store.set_meta(last_session={'engine': engine_text, 'runs': finished[0], 'wall_s': wall,
                                 'runs_per_min': 60.0 * finished[0] / wall})
    progress.finish()


def _store_results(outcomes, inputs, spec, store, sim_sha, progress, finished):
    required = spec.required_metrics()
    for raw in outcomes:
        if raw.get('interrupted'):
            raise KeyboardInterrupt  # adcs_sim got the interrupt before the driver did
        run, text = inputs[raw['run_id']]
        row, blobs = runner.evaluate(raw, run, spec.base, required, sim_sha)
        blobs['overrides_yaml'] = text
        store.add_run(row, blobs)
        finished[0] += 1
        engine = row['failure'] == runner.ENGINE
        progress.update(failed=row['status'] != 'OK' and not engine, not_run=engine)


# -- rerun --

def inputs_from_stored(row, overrides_text):
    """The RunInputs a run was stored with (its overrides file and in_* columns)."""
    run = dispersions.RunInputs(row['run_id'], row['seed'])
    run.inputs.update((k, v) for k, v in row.items() if k.startswith('in_'))
    doc = yaml.safe_load(overrides_text) or {}
    for key, value in _flatten_typed(doc).items():
        if key.startswith('plant/'):
            run.plant[key[len('plant/'):]] = value
        else:
            run.both[key] = value
    return run


def _flatten_typed(node, prefix=''):
    out = {}
    for k, v in node.items():
        key = prefix + '/' + str(k) if prefix else str(k)
        if isinstance(v, dict):
            out.update(_flatten_typed(v, key))
        else:
            out[key] = v
    return out


def rerun(out_dir, run_id, adcs_sim=None, csv=None, out_every=None, log=_log):
    """Run one stored run again with a CSV; returns 0 when its metrics equal the stored ones
    bit for bit, 1 otherwise."""
    store = Store(out_dir)
    try:
        base = store.load_base()
        spec = spec_mod.from_stored(store.meta('spec'), base)
        rows = {r['run_id']: r for r in store.rows()}
        if run_id not in rows:
            raise CampaignError('run %d is not in %s (stored: %s)' % (
                run_id, out_dir, _id_ranges(sorted(rows))))
        row, blobs = rows[run_id], store.blobs(run_id) or {}
        timeout, sim_sha = store.meta('run_timeout_s'), store.meta('adcs_sim_sha256')
        stored_sim = store.meta('adcs_sim')
    finally:
        store.close()
    if not blobs.get('overrides_yaml'):
        raise CampaignError('run %d has no stored inputs (its inputs could not be drawn: %s)'
                            % (run_id, row.get('error')))
    sim = paths.find_adcs_sim(adcs_sim or (stored_sim if os.path.exists(stored_sim) else None))
    if runner.file_sha256(sim) != sim_sha:
        log('warning: %s is not the build the campaign ran (sha256 differs): metrics may '
            'differ' % sim)
    regenerated = runner.overrides_yaml(spec.sample(run_id))
    log('inputs: stored overrides file; regenerated from the seed and run id: %s'
        % ('identical' if regenerated == blobs['overrides_yaml'] else 'DIFFERENT'))
    csv = csv or os.path.join(out_dir, 'rerun', 'run_%d.csv' % run_id)
    os.makedirs(os.path.dirname(os.path.abspath(csv)), exist_ok=True)
    run = inputs_from_stored(row, blobs['overrides_yaml'])
    task = runner.make_task(run_id, row['seed'], blobs['overrides_yaml'], spec.mission, sim,
                            3.0 * timeout, csv=os.path.abspath(csv), scratch=_scratch(out_dir))
    if out_every:
        task['out_every'] = out_every
    try:
        raw = runner.execute(task, base.files)
    finally:
        shutil.rmtree(_scratch(out_dir), ignore_errors=True)
    new_row, _ = runner.evaluate(raw, run, base, spec.required_metrics(), sim_sha)
    return _compare(row, blobs, new_row, raw, csv, log)


def _compare(row, blobs, new_row, raw, csv, log):
    print('run %d (seed %d): %s%s; CSV %s' % (row['run_id'], row['seed'], new_row['status'],
                                             ' (%s)' % new_row['error'] if new_row['error']
                                             else '', csv))
    old = json.loads(blobs['summary_json']) if blobs.get('summary_json') else None
    new = json.loads(raw['summary_json']) if raw.get('summary_json') else None
    if old is None or new is None:
        same = old is None and new is None and row['error'] == new_row['error']
        print('metrics: %s' % ('none stored and none produced; same error' if same else
                               'cannot compare (stored %s, now %s)' % (
                                   'none' if old is None else 'some',
                                   'none' if new is None else 'some')))
        return 0 if same else 1
    diffs = [k for k in sorted(set(old) | set(new)) if old.get(k) != new.get(k)]
    identical = not diffs and blobs['summary_json'] == raw['summary_json']
    if identical:
        print('metrics: identical bit for bit (%d values, same summary JSON text)' % len(old))
        return 0
    print('metrics: DIFFERENT in %d keys' % len(diffs))
    for k in diffs[:30]:
        print('  %s: stored %r, now %r' % (k, old.get(k), new.get(k)))
    return 1


def _id_ranges(ids):
    if not ids:
        return 'none'
    return '%d..%d' % (ids[0], ids[-1]) if ids == list(range(ids[0], ids[-1] + 1)) else \
        ', '.join(map(str, ids[:20]))
