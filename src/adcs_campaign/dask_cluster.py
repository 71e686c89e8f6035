"""scripts/adcs_dask_scheduler and scripts/adcs_dask_worker: Debian's Dask scheduler and
worker (python3-distributed, `dask scheduler` / `dask worker`) set up for campaigns.

adcs_dask_scheduler --host HOST [--port 8786] [dask scheduler options]
    Every listener on HOST: the scheduler, and its dashboard (HTTP: status, metrics) on
    HOST:8787 unless --dashboard-address or --no-dashboard is given (Dask's own default
    is every interface). Then it is the Dask scheduler (exec).

adcs_dask_worker SCHEDULER [dask worker options]     (the options: dask worker --help)
    A Dask worker that can run the campaign's tasks, from a plain shell:
      * PYTHONPATH starts with the directory this adcs_campaign package is in, and ADCS_SIM
        is this checkout's adcs_sim (used where the driver's adcs_sim path does not exist
        on this host; the driver compares the SHA-256 of the build each run used);
      * every listener (workers, nannies, worker dashboards) on one host: --host when
        given (or --listen-address / --interface), else the address of this host's
        interface towards the scheduler;
      * every temporary file of the worker in one directory, TMPDIR/adcs_dask_worker_*:
        Dask's worker directories (--local-directory, unless given) and each run's
        configuration, with TMPDIR pointing there. It is removed when the worker ends, by
        whatever means (Ctrl-C, SIGTERM, its processes killed); the directory of a wrapper
        killed by SIGKILL is removed by the next adcs_dask_worker started on the host (its
        lock is free).
    The wrapper stays the parent of `dask worker` (its own process group, ended with the
    wrapper: setpriv --pdeathsig), passes it SIGINT, SIGTERM and SIGHUP, and exits with its
    status (128 + signal if it was killed).
"""

import fcntl
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from . import paths
from .errors import CampaignError

WORKDIR_PREFIX = 'adcs_dask_worker_'
LOCK_NAME = '.lock'
SCHEDULER_DASHBOARD_PORT = 8787
FORWARDED = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def _option(argv, *names):
    """The value of the last of the options `names` in argv (`--x V` or `--x=V`), else
    None; True for a flag without a value (names ending in '!')."""
    value = None
    for i, a in enumerate(argv):
        for n in names:
            if n.endswith('!') and a == n[:-1]:
                value = True
            elif a == n and i + 1 < len(argv):
                value = argv[i + 1]
            elif a.startswith(n + '='):
                value = a[len(n) + 1:]
    return value


def _dask(verb):
    """The command of Debian's `dask VERB` (the non-deprecated form of dask-VERB)."""
    for directory in ('/usr/bin', os.path.dirname(sys.executable)):
        exe = os.path.join(directory, 'dask')
        if os.access(exe, os.X_OK):
            return [exe, verb]
    exe = shutil.which('dask-' + verb)
    if exe:
        return [exe]
    raise CampaignError('dask %s not found: install Debian\'s python3-distributed' % verb)


def _has_dashboard_option(argv):
    return _option(argv, '--dashboard-address', '--dashboard!', '--no-dashboard!') is not None


def scheduler_command(argv):
    host = _option(argv, '--host')
    if not host:
        raise CampaignError('--host HOST is required: the address to listen on (the one the '
                            'workers and the driver reach; 127.0.0.1 for this machine only)')
    extra = [] if _has_dashboard_option(argv) else [
        '--dashboard-address', '%s:%d' % (_bracket(host), SCHEDULER_DASHBOARD_PORT)]
    return _dask('scheduler') + list(argv) + extra


def scheduler_main(argv):
    try:
        cmd = scheduler_command(argv)
    except CampaignError as e:
        sys.stderr.write('adcs_dask_scheduler: error: %s\n' % e)
        return 2
    os.execv(cmd[0], cmd)


def _bracket(host):
    return '[%s]' % host if ':' in host and not host.startswith('[') else host


def _worker_host(scheduler, argv):
    """The host every listener of the worker binds to."""
    listen = _option(argv, '--listen-address')
    if listen:
        from distributed.comm import get_address_host
        return get_address_host(listen)
    from distributed.utils import get_ip, get_ip_interface
    if _option(argv, '--interface'):
        return get_ip_interface(_option(argv, '--interface'))
    if _option(argv, '--host'):
        return _option(argv, '--host')
    from distributed.comm import get_address_host
    return get_ip(get_address_host(scheduler))


def worker_command(scheduler, argv, workdir):
    """(command, environment) of the Dask worker; `argv` are dask worker options."""
    host = _worker_host(scheduler, argv)
    extra = []
    if not any(_option(argv, o) for o in ('--host', '--listen-address', '--interface')):
        extra += ['--host', host]
    if not _has_dashboard_option(argv):
        extra += ['--dashboard-address', '%s:0' % _bracket(host)]
    if not _option(argv, '--local-directory'):
        extra += ['--local-directory', workdir]
    env = dict(os.environ, TMPDIR=workdir)
    package_parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env['PYTHONPATH'] = os.pathsep.join(
        [package_parent] + [p for p in env.get('PYTHONPATH', '').split(os.pathsep) if p])
    if not env.get('ADCS_SIM'):
        try:
            env['ADCS_SIM'] = paths.find_adcs_sim()
        except CampaignError:  # the driver's path must then exist on this host
            pass
    setpriv = ['/usr/bin/setpriv', '--pdeathsig', 'TERM', '--'] if os.path.exists(
        '/usr/bin/setpriv') else []
    return setpriv + _dask('worker') + [scheduler] + list(argv) + extra, env


def _purge_stale(parent):
    """Remove the directories of adcs_dask_worker wrappers that are gone (lock free)."""
    for name in os.listdir(parent):
        path = os.path.join(parent, name)
        if not name.startswith(WORKDIR_PREFIX) or not os.path.isdir(path):
            continue
        try:
            with open(os.path.join(path, LOCK_NAME)) as f:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except FileNotFoundError:  # being created, or its lock is gone: only if old
            if time.time() - os.stat(path).st_mtime < 60:
                continue
        except OSError:  # locked: its wrapper is alive
            continue
        shutil.rmtree(path, ignore_errors=True)


def _make_workdir():
    parent = tempfile.gettempdir()
    _purge_stale(parent)
    workdir = tempfile.mkdtemp(prefix=WORKDIR_PREFIX, dir=parent)
    lock = open(os.path.join(workdir, LOCK_NAME), 'w')
    fcntl.flock(lock, fcntl.LOCK_EX)
    return workdir, lock


def _exit_status(returncode):
    return 128 - returncode if returncode < 0 else returncode


def worker_main(argv):
    if not argv or argv[0].startswith('-'):
        if argv and argv[0] in ('-h', '--help'):
            sys.stdout.write(__doc__[__doc__.index('adcs_dask_worker SCHEDULER'):])
            return 0
        sys.stderr.write('usage: adcs_dask_worker SCHEDULER [dask worker options], e.g. '
                         'adcs_dask_worker tcp://127.0.0.1:8786 --nworkers 2 --nthreads 1\n')
        return 2
    workdir, lock = _make_workdir()
    try:
        cmd, env = worker_command(argv[0], argv[1:], workdir)
        sys.stderr.write('adcs_dask_worker: adcs_campaign from %s, adcs_sim %s, temporary '
                         'directory %s (removed at exit)\nadcs_dask_worker: %s\n' % (
                             env['PYTHONPATH'].split(os.pathsep)[0],
                             env.get('ADCS_SIM', 'the driver\'s path'), workdir, ' '.join(cmd)))
        sys.stderr.flush()
        return _supervise(cmd, env)
    except CampaignError as e:
        sys.stderr.write('adcs_dask_worker: error: %s\n' % e)
        return 2
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
        lock.close()


def _supervise(cmd, env):
    """Run cmd in its own process group, passing it the stop signals; its exit status."""
    child = subprocess.Popen(cmd, env=env, stdin=subprocess.DEVNULL, process_group=0)

    def forward(signum, frame):
        try:
            os.killpg(child.pid, signum)
        except ProcessLookupError:
            pass

    for s in FORWARDED:
        signal.signal(s, forward)
    status = _exit_status(child.wait())
    try:  # what the worker left of its group (it was killed): nothing may outlive it
        os.killpg(child.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    return status
