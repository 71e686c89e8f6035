"""Command line of scripts/adcs_campaign: the verbs run, report, rerun, validate and bench.

Exit status: 0 done (with `run --check` / `report --check`: and every requirement PASS),
1 campaign error (invalid spec, adcs_sim missing, bad DIR), 2 usage error, 3 engine failure
(some runs did not run: stored FAILED, kind engine, with the reason; `run --resume` runs
them), 4 a requirement is not PASS under --check, 130 interrupted (resume with --resume).
"""

import argparse
import signal
import sys

from . import engines
from .errors import CampaignError, EngineFailure

EPILOG = ('Engines: the default is a pool of --workers adcs_sim processes on this machine; '
          '--cluster local starts a Dask LocalCluster on 127.0.0.1; --scheduler '
          'tcp://HOST:8786 uses a running Dask cluster (start it with scripts/adcs_dask_scheduler '
          'and scripts/adcs_dask_worker; adcs_campaign.engines has the caveats). Results are '
          'identical whatever the engine. Exit status 3: some runs did not run (engine failure: '
          'a worker that cannot import adcs_campaign, no worker, the scheduler gone); they are '
          'counted by no requirement, and --resume runs them.')


def _positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError('must be a positive integer, got %r' % text)
    if v < 1:
        raise argparse.ArgumentTypeError('must be a positive integer, got %r' % text)
    return v


def _positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError('must be a positive number, got %r' % text)
    if not v > 0:
        raise argparse.ArgumentTypeError('must be a positive number, got %r' % text)
    return v


def parser():
    p = argparse.ArgumentParser(
        prog='adcs_campaign', description='Monte Carlo campaigns of the cubesat_adcs mission '
        'with adcs_sim: dispersed truth, nominal flight software, requirement verdicts with '
        'their statistical confidence.', epilog=EPILOG)
    sub = p.add_subparsers(dest='verb', metavar='VERB')
    sub.required = True
    r = sub.add_parser('run', help='run (or resume) a campaign, then write its report',
                       description='Run N dispersed missions and store each as it finishes in '
                       'DIR/campaign.sqlite, then write DIR/report.md.', epilog=EPILOG)
    r.add_argument('--spec', metavar='SPEC.yaml', help='campaign spec (optional with '
                   '--resume: the stored one)')
    r.add_argument('--runs', metavar='N', type=_positive_int, required=True,
                   help='number of runs (ids 1..N)')
    r.add_argument('--out', metavar='DIR', required=True, help='campaign directory')
    r.add_argument('--workers', metavar='K', type=_positive_int,
                   help='parallel runs (default: os.cpu_count()); with --cluster local the '
                   'number of Dask workers')
    g = r.add_mutually_exclusive_group()
    g.add_argument('--cluster', choices=['local'], help='a Dask LocalCluster on 127.0.0.1')
    g.add_argument('--scheduler', metavar='tcp://HOST:PORT', help='an existing Dask cluster')
    r.add_argument('--resume', action='store_true', help='continue the campaign in DIR, '
                   'skipping stored runs (also extends it to a larger N); runs that did not run '
                   '(engine failure) or timed out are run again, other FAILED runs are kept '
                   '(their failure is a result of their inputs)')
    r.add_argument('--engine-wait', metavar='S', type=_positive_float,
                   default=engines.ENGINE_WAIT_S, help='Dask: how long runs wait for a worker '
                   '(or a scheduler that does not answer) before they are stored as not run '
                   '(engine failure) and the campaign stops (default %(default)g)')
    r.add_argument('--adcs-sim', metavar='PATH', help='adcs_sim executable (default: the '
                   'catkin devel space next to the repository, or rospkg)')
    r.add_argument('--run-timeout', metavar='S', type=_positive_float,
                   help='wall-clock limit of one run (default: spec run_timeout_s, else 10 x '
                   'a measured nominal run)')
    r.add_argument('--no-report', action='store_true', help='skip the report at the end')
    r.add_argument('--check', action='store_true', help='exit 4 unless every requirement PASS')
    r.add_argument('--quiet', action='store_true', help='no progress line')
    rep = sub.add_parser('report', help='tables, figures and verdicts of a campaign',
                         description='Write DIR/report.md, DIR/summary.json and DIR/*.png '
                         'from DIR/campaign.sqlite.')
    rep.add_argument('dir', metavar='DIR')
    rep.add_argument('--check', action='store_true', help='exit 4 unless every requirement PASS')
    rr = sub.add_parser('rerun', help='one run again with its CSV; compares its metrics',
                        description='Run RUN_ID again from its stored inputs with a CSV '
                        '(adcs_sim --out) and say whether its metrics equal the stored ones '
                        'bit for bit (exit 0) or not (exit 1).')
    rr.add_argument('dir', metavar='DIR')
    rr.add_argument('run_id', metavar='RUN_ID', type=int)
    rr.add_argument('--csv', metavar='FILE', help='CSV path (default: DIR/rerun/run_ID.csv)')
    rr.add_argument('--out-every', metavar='S', type=_positive_float,
                    help='CSV row interval [s] (default: every tick)')
    rr.add_argument('--adcs-sim', metavar='PATH', help='adcs_sim executable (default: the '
                    'stored path)')
    v = sub.add_parser('validate', help='check a spec without running anything',
                       description='Validate SPEC.yaml against the base configuration and '
                       'print the runs\' first inputs.')
    v.add_argument('--spec', metavar='SPEC.yaml', required=True)
    b = sub.add_parser('bench', help='throughput, parallel efficiency, per-run overhead',
                       description='Time N runs of SPEC directly with adcs_sim (1 and 2 at a '
                       'time) and through the campaign (1 and 2 workers); print runs/min, the '
                       'parallel efficiency and the per-run overhead.')
    b.add_argument('--spec', metavar='SPEC.yaml', help='default: config/campaigns/default.yaml')
    b.add_argument('--runs', metavar='N', type=_positive_int, default=8)
    b.add_argument('--rounds', metavar='R', type=_positive_int, default=2,
                   help='interleaved rounds (medians are printed)')
    b.add_argument('--adcs-sim', metavar='PATH')
    return p


def _verdict_status(summary, check):
    """With --check: 3 if some runs did not run, 4 unless every verdict is PASS."""
    if not check or summary is None:
        return 0
    if summary['runs_not_run']:
        return 3
    return 0 if all(r['verdict'] == 'PASS' for r in summary['requirements']) else 4


def _terminate(signum, frame):
    raise KeyboardInterrupt  # SIGTERM (a batch system, kill): stop like Ctrl-C, resumable


def _usage_error(message):
    sys.stderr.write('adcs_campaign run: error: %s\n' % message)
    return 2


def main(argv=None):
    args = parser().parse_args(sys.argv[1:] if argv is None else argv)
    signal.signal(signal.SIGTERM, _terminate)
    try:
        if args.verb == 'run':
            if not args.spec and not args.resume:
                return _usage_error('--spec SPEC.yaml is required (optional only with --resume)')
            if args.workers and args.scheduler:
                return _usage_error('--workers does not apply to --scheduler (the cluster has '
                                    'its workers)')
            from . import campaign
            summary = campaign.run_campaign(
                args.spec, args.runs, args.out, workers=args.workers, cluster=args.cluster,
                scheduler=args.scheduler, resume=args.resume, adcs_sim=args.adcs_sim,
                run_timeout=args.run_timeout, report=not args.no_report, quiet=args.quiet,
                engine_wait=args.engine_wait)
            return _verdict_status(summary, args.check)
        if args.verb == 'report':
            from . import report
            return _verdict_status(report.write_report(args.dir), args.check)
        if args.verb == 'rerun':
            from . import campaign
            return campaign.rerun(args.dir, args.run_id, adcs_sim=args.adcs_sim, csv=args.csv,
                                  out_every=args.out_every)
        if args.verb == 'validate':
            return _validate(args.spec)
        if args.verb == 'bench':
            from . import bench
            bench.bench(args.spec, args.runs, args.rounds, args.adcs_sim)
            return 0
    except EngineFailure as e:
        sys.stderr.write('adcs_campaign: error: %s\n' % e)
        return 3
    except CampaignError as e:
        sys.stderr.write('adcs_campaign: error: %s\n' % e)
        return 1
    except KeyboardInterrupt:
        return 130
    return 2


def _validate(path):
    from . import spec as spec_mod
    from . import runner
    s = spec_mod.load(path)
    print('%s: valid; %d dispersions, %d requirements, base %s' % (
        path, len(s.dispersions), len(s.requirements), s.mission['config_dir']))
    print(runner.overrides_yaml(s.sample(1)), end='')
    return 0


if __name__ == '__main__':
    sys.exit(main())
