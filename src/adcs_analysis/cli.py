"""Command line of scripts/analyze: bags in, figures + metrics.json + summary.md out."""

import argparse
import gc
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from . import analysis
from . import bagio
from . import config
from . import report


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog='analyze',
        description='Turn cubesat_adcs mission bags into the report\'s figures, metrics.json '
                    'and summary.md. Needs only rosbag (message definitions come from the '
                    'bag), numpy, matplotlib and yaml.')
    p.add_argument('bags', nargs='+', metavar='BAG', help='mission bag(s) recorded by the graph')
    p.add_argument('--out', metavar='DIR',
                   help='output directory (default: <directory of the first bag>/analysis)')
    p.add_argument('--config-dir', metavar='DIR', default=config.DEFAULT_CONFIG_DIR,
                   help='project config directory (default: %(default)s)')
    p.add_argument('--jobs', '-j', metavar='N', type=int, default=default_jobs(),
                   help='processes drawing the figures (default: the %(default)s CPUs '
                        'available; 1: all in this process)')
    return p.parse_args(argv)


def _unique_prefixes(runs):
    seen = {}
    for a in runs:
        seen[a.prefix] = seen.get(a.prefix, 0) + 1
    for a in runs:
        if seen[a.prefix] > 1:
            a.prefix = '%s%s_' % (a.prefix, a.stem)


def _draw(fn, args, path):
    """(file name or None, reason if not drawn, warning or None) of one figure."""
    from . import figures
    try:
        fn(*args, path)
        return os.path.basename(path), None, None
    except figures.Skip as e:
        return None, str(e), None
    except Exception as e:  # a figure must not stop the others; reported and fails the run
        return None, 'failed (%s: %s)' % (type(e).__name__, e), 'warning: %s failed: %s: %s' % (
            os.path.basename(path), type(e).__name__, e)


def _outcome(drawn, log):
    """(file name or None, reason if not drawn) of a _draw result, its warning logged."""
    name, why, warning = drawn
    if warning:
        log(warning)
    return name, why


_TASKS = []  # the (function, arguments) of each task, for the forked workers


def _run_task(i):
    fn, args = _TASKS[i]
    return fn(*args)


def parallel_map(tasks, processes):
    """[fn(*args) for fn, args in tasks], computed by up to processes forked workers, which
    inherit this process's memory (the analysed data) and send back only the results. A
    worker that dies raises BrokenProcessPool here."""
    processes = min(processes, len(tasks))
    if processes <= 1:
        return [fn(*args) for fn, args in tasks]
    _TASKS[:] = tasks
    gc.freeze()  # the workers' garbage collector then leaves the inherited objects' pages alone
    try:
        with ProcessPoolExecutor(processes, multiprocessing.get_context('fork')) as pool:
            return list(pool.map(_run_task, range(len(tasks))))
    finally:
        gc.unfreeze()
        del _TASKS[:]


def default_jobs():
    """The CPUs this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


EXIT_OK, EXIT_FAILED, EXIT_INCOMPLETE = 0, 1, 4


def _read_bags(paths, cfg, config_dir, log):
    """[(BagData with its cfg, its mission metrics, a note, its per-tick error angles)] of
    every bag (analysis.mission_metrics), or None when one is unreadable (said in the log)."""
    read, errors = [], []
    for path in paths:
        size = os.path.getsize(path) / 1e6 if os.path.exists(path) else 0.0
        log('reading %s (%.1f MB) ...' % (path, size))
        try:
            # A bag with adcs/metadata says what its run used; older ones need config/.
            meta = bagio.read_metadata(path) if os.path.exists(path) else None
            run_cfg = config.from_metadata(meta) if meta else cfg
            d = bagio.read_bag(path, run_cfg.control_period_s, run_cfg.epoch_unix_s, meta)
            d.cfg = run_cfg
        except (bagio.BagError, config.ConfigError) as e:
            errors.append(str(e))
            log('error: %s' % e)
            continue
        state = d.tables.get('state')
        log('  read in %.1f s: %s truth ticks%s' % (
            d.read_time_s, len(state) if state is not None else 'no',
            '' if not d.missing else '; missing topic(s): ' + ', '.join(d.missing)))
        read.append((d,) + analysis.mission_metrics(path, config_dir))
    if errors and len(paths) > 1:
        log('error: %d of %d bags unreadable; nothing written' % (len(errors), len(paths)))
    return None if errors else read


def _draw_figures(runs, out, jobs, log):
    """Draws every figure; sets each run's figures and figures_skipped. Returns (comparison
    figures drawn, {comparison figure: why not}, whether a figure failed)."""
    from . import figures  # matplotlib only once the input is known to be good
    plans = [(a, figures.figure_plan(a)) for a in runs]
    comparisons = figures.COMPARISONS if len(runs) > 1 else []
    tasks = [(fn, (a,), os.path.join(out, a.prefix + stem + '.png'))
             for a, plan in plans for stem, fn in plan]
    tasks += [(fn, (runs,), os.path.join(out, stem + '.png')) for stem, fn in comparisons]
    drawn = iter(parallel_map([(_draw, task) for task in tasks], jobs))
    failed = False
    for a, plan in plans:
        for note in a.notes:
            log('  %s: %s' % (a.stem, note))
        a.figures, a.figures_skipped = [], {}
        for stem, _ in plan:
            name, why = _outcome(next(drawn), log)
            if name:
                a.figures.append(name)
            else:
                a.figures_skipped[a.prefix + stem] = why
                failed = failed or why.startswith('failed')
                log('  %s: figure %s not drawn: %s' % (a.stem, a.prefix + stem, why))
    comparison, comparison_skipped = [], {}
    for stem, _ in comparisons:
        name, why = _outcome(next(drawn), log)
        if name:
            comparison.append(name)
        else:
            comparison_skipped[stem] = why
            failed = failed or why.startswith('failed')
            log('  figure %s not drawn: %s' % (stem, why))
    return comparison, comparison_skipped, failed


def main(argv=None, log=None):
    """Runs the analysis; returns the exit status: 0 ok, 1 unreadable input or a failure, 4 a
    bag does not hold its whole run (everything is written, and says so)."""
    log = log or (lambda s: print(s, flush=True))
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        cfg = config.load_config(args.config_dir)
    except config.ConfigError as e:
        log('error: %s' % e)
        return 1
    out = args.out or os.path.join(os.path.dirname(os.path.abspath(args.bags[0])), 'analysis')
    read = _read_bags(args.bags, cfg, args.config_dir, log)
    if read is None:
        return 1
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        log('error: cannot create the output directory %s: %s' % (out, e))
        return 1
    started = time.time()
    runs = [analysis.analyze(d, d.cfg, summary, note, series)
            for d, summary, note, series in read]
    _unique_prefixes(runs)
    comparison, comparison_skipped, failed = _draw_figures(runs, out, args.jobs, log)
    metrics_path = report.write_metrics_json(runs, os.path.join(out, 'metrics.json'),
                                             comparison)
    summary_path = report.write_summary(runs, os.path.join(out, 'summary.md'), comparison,
                                        comparison_skipped)
    log('analysis and figures: %.1f s; bag reading: %s' % (
        time.time() - started, ', '.join('%.1f s' % r[0].read_time_s for r in read)))
    log('figures (%d PNG): %s' % (sum(len(a.figures) for a in runs) + len(comparison),
                                  os.path.abspath(out)))
    log('summary: %s' % os.path.abspath(summary_path))
    log('metrics: %s' % os.path.abspath(metrics_path))
    incomplete = [a for a in runs if not a.metrics['recording']['complete']]
    for a in incomplete:
        log('INCOMPLETE BAG %s: %s' % (a.path, '; '.join(a.metrics['recording']['problems'])))
    if failed:
        return EXIT_FAILED
    return EXIT_INCOMPLETE if incomplete else EXIT_OK
