"""`adcs_campaign bench`: campaign throughput, parallel efficiency and per-run overhead.

For the first N runs of a spec (default: config/campaigns/default.yaml, detumbling + one
orbit) it times, in interleaved rounds:
  direct x1   each run's adcs_sim command (same flags, config directories prepared
              beforehand) one after the other: the cost of the simulation alone
  direct x2   the same, two processes at a time: what the machine itself scales to
  campaign K  `adcs_campaign run --workers K --no-report --run-timeout 600` for K = 1, 2
              (a fresh DIR each): the run phase (from the first submission to the last
              commit), the whole command (Python start, validation, storage; the timeout is
              given so no calibration run is made) and its CPU time with its children
and prints runs/min, the parallel efficiency r2 / (2 r1), the per-run overhead
(campaign x1 run phase - direct x1) / direct x1, the CPU overhead (less sensitive to other
load on the machine) and the time 1,000 runs would take.
The numbers are medians over the rounds; the load average is printed, since a shared
machine changes them.
"""

import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

from . import paths
from . import runner
from . import spec as spec_mod
from .storage import Store

RUN_TIMEOUT_S = 600.0  # given, so the timing has no calibration run (one per campaign)


def _direct_commands(spec, runs, sim, work):
    cmds = []
    for i in range(1, runs + 1):
        inputs = spec.sample(i)
        d = os.path.join(work, 'run_%d' % i)
        task = runner.make_task(i, inputs.seed, runner.overrides_yaml(inputs), spec.mission,
                                sim, 0)
        runner.write_config(spec.base.files, task['overrides_yaml'], os.path.join(d, 'config'))
        cmd = runner.command(task, os.path.join(d, 'config'), os.path.join(d, 's.json'),
                             os.path.join(d, 'c.json'))
        cmds.append(cmd)
    return cmds


def _machine_busy():
    """CPU seconds the whole machine spent busy (all processes), from /proc/stat."""
    try:
        with open('/proc/stat') as f:
            v = [int(x) for x in f.readline().split()[1:]]
    except (OSError, ValueError):
        return 0.0
    idle = v[3] + (v[4] if len(v) > 4 else 0)
    return (sum(v[:8]) - idle) / float(os.sysconf('SC_CLK_TCK'))


def _children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _direct(cmds, parallel):
    """(wall, CPU) seconds of running cmds `parallel` at a time."""
    t0, c0 = time.monotonic(), _children_cpu()
    running = []
    for cmd in cmds:
        while len(running) >= parallel:
            running.pop(0).wait()
        running.append(subprocess.Popen(cmd, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL))
    for p in running:
        p.wait()
    return time.monotonic() - t0, _children_cpu() - c0


def _campaign(spec_path, runs, workers, sim, work):
    out = tempfile.mkdtemp(prefix='bench_campaign_', dir=work)
    shutil.rmtree(out)
    cli = os.path.join(paths.SOURCE_ROOT, 'scripts', 'adcs_campaign')
    cmd = [sys.executable, cli] if os.path.exists(cli) else ['adcs_campaign']
    t0, c0 = time.monotonic(), _children_cpu()
    subprocess.run(cmd + ['run', '--spec', spec_path, '--runs', str(runs), '--out', out,
                          '--workers', str(workers), '--no-report', '--quiet',
                          '--adcs-sim', sim, '--run-timeout', str(RUN_TIMEOUT_S)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    whole, cpu = time.monotonic() - t0, _children_cpu() - c0
    store = Store(out)
    session = store.meta('last_session')
    failed = sum(r['status'] != 'OK' for r in store.rows())
    store.close()
    shutil.rmtree(out, ignore_errors=True)
    return session['wall_s'], whole, cpu, failed


def bench(spec_path=None, runs=8, rounds=2, adcs_sim=None, out=print):
    spec_path = spec_path or os.path.join(paths.default_config_dir(), 'campaigns',
                                          'default.yaml')
    spec = spec_mod.load(spec_path)
    sim = paths.find_adcs_sim(adcs_sim)
    work = tempfile.mkdtemp(prefix='adcs_campaign_bench_')
    t = {k: [] for k in ('d1', 'd2', 'c1', 'c2', 'c1_whole', 'c2_whole', 'd1_cpu', 'c1_cpu')}
    failed = 0
    t0, busy0, own0 = time.monotonic(), _machine_busy(), _children_cpu()
    load = [os.getloadavg()[0]]
    try:
        cmds = _direct_commands(spec, runs, sim, work)
        for _ in range(rounds):
            wall, cpu = _direct(cmds, 1)
            t['d1'].append(wall)
            t['d1_cpu'].append(cpu)
            c1, w1, cpu1, f1 = _campaign(spec_path, runs, 1, sim, work)
            t['d2'].append(_direct(cmds, 2)[0])
            c2, w2, _, f2 = _campaign(spec_path, runs, 2, sim, work)
            for k, v in (('c1', c1), ('c1_whole', w1), ('c1_cpu', cpu1), ('c2', c2),
                         ('c2_whole', w2)):
                t[k].append(v)
            failed += f1 + f2
            load.append(os.getloadavg()[0])
    finally:
        shutil.rmtree(work, ignore_errors=True)
    m = {k: statistics.median(v) for k, v in t.items()}
    res = _summarise(m, runs, spec, load, failed)
    wall = time.monotonic() - t0
    res['other_load_cores'] = max(0.0, (_machine_busy() - busy0) - (_children_cpu() - own0)) / wall
    for line in _lines(res, runs, rounds, spec_path):
        out(line)
    return res


def _summarise(m, runs, spec, load, failed):
    rate = lambda s: 60.0 * runs / s  # noqa: E731
    return {'runs': runs, 'duration_s': spec.mission['duration_s'], 'failed_runs': failed,
            'direct_s_per_run': m['d1'] / runs,
            'direct_runs_per_min_1': rate(m['d1']), 'direct_runs_per_min_2': rate(m['d2']),
            'machine_efficiency': rate(m['d2']) / (2 * rate(m['d1'])),
            'campaign_runs_per_min_1': rate(m['c1']), 'campaign_runs_per_min_2': rate(m['c2']),
            'parallel_efficiency': rate(m['c2']) / (2 * rate(m['c1'])),
            'overhead_fraction': (m['c1'] - m['d1']) / m['d1'],
            'overhead_fraction_whole_command': (m['c1_whole'] - m['d1']) / m['d1'],
            'overhead_fraction_cpu': (m['c1_cpu'] - m['d1_cpu']) / m['d1_cpu'],
            'minutes_for_1000_runs': 1000.0 / rate(m['c2']),
            'load_average': load, 'raw_s': m}


def _lines(r, runs, rounds, spec_path):
    yield 'bench: adcs_campaign, %d runs of %s s (%s), median of %d rounds' % (
        runs, r['duration_s'], os.path.basename(spec_path), rounds)
    yield '  adcs_sim directly, 1 at a time   %7.1f runs/min  (%.3f s per run)' % (
        r['direct_runs_per_min_1'], r['direct_s_per_run'])
    yield '  adcs_sim directly, 2 at a time   %7.1f runs/min  (machine efficiency %.2f)' % (
        r['direct_runs_per_min_2'], r['machine_efficiency'])
    yield '  campaign, 1 worker               %7.1f runs/min' % r['campaign_runs_per_min_1']
    yield '  campaign, 2 workers              %7.1f runs/min' % r['campaign_runs_per_min_2']
    yield '  parallel efficiency              %7.2f  (2-worker / (2 x 1-worker))' % (
        r['parallel_efficiency'])
    yield '  per-run overhead                 %+6.1f %%  of a run (run phase vs direct)' % (
        100 * r['overhead_fraction'])
    yield ('  whole command overhead           %+6.1f %%  (Python start, validation, storage; '
           '%d runs)' % (100 * r['overhead_fraction_whole_command'], runs))
    yield ('  CPU overhead                     %+6.1f %%  (CPU of the whole command vs adcs_sim '
           'alone)' % (100 * r['overhead_fraction_cpu']))
    yield '  1,000 runs with 2 workers        %7.1f min' % r['minutes_for_1000_runs']
    yield '  load average (1 min) during      %s' % ', '.join('%.1f' % x for x in r['load_average'])
    yield '  other processes used             %7.2f cores on average during the bench (of %d)' % (
        r['other_load_cores'], os.cpu_count() or 1)
    if r['failed_runs']:
        yield '  note: %d FAILED runs among the campaign runs' % r['failed_runs']


if __name__ == '__main__':
    print(json.dumps(bench(), indent=1))
