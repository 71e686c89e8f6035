"""Where the runs execute. Every engine calls runner.execute(task, base_files) once per run
and yields the outcomes as they finish; the results do not depend on the engine, the number
of workers or the completion order (a run's inputs come from the campaign seed and its id).

embedded (default, `--workers K`, K defaults to os.cpu_count())
    A pool of K threads, each starting one adcs_sim process at a time: the work is in the
    processes (one per core), the threads only wait on them, so no Python process is forked
    or pickled per run and the per-run overhead stays small. The runs are in a process group
    whose leader kills them if the driver dies, even by SIGKILL (runner.process_group).

local Dask cluster (`--cluster local`, `--workers K` Dask workers)
    distributed.LocalCluster(n_workers=K, threads_per_worker=1, processes=True,
    host='127.0.0.1', dashboard_address=None): worker processes listening on the loopback
    interface only, no dashboard.

existing Dask cluster (`--scheduler tcp://HOST:8786`)
    Client(address). To build one over several hosts (same Dask version everywhere):
        host A:   dask-scheduler --host HOST_A --port 8786      # --host: the address to bind
        each host: dask-worker tcp://HOST_A:8786 --nthreads 1 --nworkers N   # N = its cores
        driver:   adcs_campaign run --spec S --runs 1000 --out DIR --scheduler tcp://HOST_A:8786
    Caveats:
      * Network: the scheduler binds to --host (use the interface the workers reach, not
        0.0.0.0 on an open network); workers open their own listening ports (pick them with
        --worker-port / --nanny-port when a firewall is in the way) and the driver must
        reach the scheduler on 8786.
      * Security: by default there is no authentication and no TLS: anyone who reaches the
        scheduler can run code on every worker. Keep it on a trusted network or a VPN/SSH
        tunnel, or configure Dask's TLS security (tls:// addresses, certificates).
      * Software: every worker needs the same adcs_sim build at the same path as the driver
        (or a shared directory such as NFS), and the adcs_campaign package importable
        (PYTHONPATH or installed). The base configuration travels with the tasks (scattered
        once to every worker); each worker thread writes it once into its local temp
        directory and then only each run's overrides file. The driver compares the SHA-256
        of the adcs_sim each worker ran with its own and stores a mismatching run as FAILED.
      * Results stay in the driver: only it writes DIR/campaign.sqlite.
"""

import concurrent.futures
import os

from . import runner
from .errors import CampaignError


class EmbeddedEngine(object):
    name = 'embedded'

    def __init__(self, workers=None):
        self.workers = workers or os.cpu_count() or 1
        runner.start_engine()
        self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=self.workers,
                                                           thread_name_prefix='adcs_run')
        self._futures = []

    def describe(self):
        return 'embedded pool, %d worker%s' % (self.workers, 's' if self.workers > 1 else '')

    def run(self, tasks, base_files):
        """Yield runner outcomes as the runs finish."""
        self._futures = [self._pool.submit(runner.execute, t, base_files) for t in tasks]
        for fut in concurrent.futures.as_completed(self._futures):
            yield fut.result()

    def close(self, interrupted=False):
        for f in self._futures:
            f.cancel()
        if interrupted:
            runner.kill_running()
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskEngine(object):
    name = 'dask'

    def __init__(self, scheduler=None, workers=None):
        try:
            import distributed
        except ImportError:
            raise CampaignError('--cluster/--scheduler need Dask distributed '
                                '(Debian: python3-distributed)')
        self._cluster = None
        if scheduler is None:
            self._cluster = distributed.LocalCluster(
                n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                processes=True, host='127.0.0.1', dashboard_address=None,
                silence_logs=40)
            address = self._cluster.scheduler_address
        else:
            address = scheduler
        try:
            self._client = distributed.Client(address, timeout=30)
        except (OSError, TimeoutError) as e:
            self.close()
            raise CampaignError('--scheduler %s: cannot connect: %s' % (address, e))
        self._distributed = distributed
        self._futures = []
        self.address = address

    def describe(self):
        n = len(self._client.scheduler_info().get('workers', {}))
        kind = 'local Dask cluster' if self._cluster else 'Dask cluster'
        return '%s at %s, %d workers' % (kind, self.address, n)

    def run(self, tasks, base_files):
        shared = self._client.scatter([base_files], broadcast=True, hash=True)[0]
        self._futures = [self._client.submit(runner.execute, t, shared, pure=False,
                                             key='adcs-run-%d-%s' % (t['run_id'], os.urandom(4)
                                                                     .hex()))
                         for t in tasks]
        for fut in self._distributed.as_completed(self._futures):
            try:
                yield fut.result()
            except Exception as e:  # a lost worker or an exception in execute itself
                run_id = int(fut.key.split('-')[2])
                yield {'run_id': run_id, 'error': 'Dask task failed: %s: %s'
                       % (type(e).__name__, e)}

    def close(self, interrupted=False):
        for f in self._futures:
            f.cancel()
        if getattr(self, '_client', None) is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_engine(workers=None, cluster=None, scheduler=None):
    if scheduler:
        return DaskEngine(scheduler=scheduler)
    if cluster == 'local':
        return DaskEngine(workers=workers)
    if cluster is not None:
        raise CampaignError("--cluster: only 'local' is supported, got %r" % cluster)
    return EmbeddedEngine(workers)
