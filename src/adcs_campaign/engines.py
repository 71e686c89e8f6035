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
    interface only, no dashboard, their directories under DIR/.scratch (removed at the end).

existing Dask cluster (`--scheduler tcp://HOST:8786`)
    Client(address). To build one over several hosts (Debian's python3-distributed 2022.12
    everywhere, and this repository, the same commit, built on every host):
        host A:     scripts/adcs_dask_scheduler --host HOST_A --port 8786
        each host:  scripts/adcs_dask_worker tcp://HOST_A:8786 --nworkers N --nthreads 1
        driver:     scripts/adcs_campaign run --spec S --runs 1000 --out DIR \
                        --scheduler tcp://HOST_A:8786
    (adcs_campaign.dask_cluster: the worker gets adcs_campaign on its PYTHONPATH and its
    checkout's adcs_sim, every listener binds to one host, its temporary files go to one
    directory removed when it ends.)
    What happens when the cluster fails: the runs wait up to --engine-wait (120 s) for a
    first worker; a worker lost mid-run has its runs rerun by Dask on the others (the
    results do not change: a run's inputs come from the seed and its id); a run whose
    task raises on the worker (e.g. it cannot import adcs_campaign), that Dask gives up
    on (KilledWorker: 3 workers died running it), that the scheduler's loss cancelled, or
    that waited --engine-wait with no worker connected comes back as an engine failure:
    a FAILED row of kind `engine` with the reason, counted by no requirement; the
    campaign then exits 3, and `--resume` runs those runs again.
    Caveats:
      * Network: the scheduler binds to --host (use the interface the workers reach, not
        0.0.0.0 on an open network); workers open their own listening ports (pick them with
        --worker-port / --nanny-port when a firewall is in the way) and the driver must
        reach the scheduler on 8786.
      * Security: by default there is no authentication and no TLS: anyone who reaches the
        scheduler can run code on every worker. Keep it on a trusted network or a VPN/SSH
        tunnel, or configure Dask's TLS security (tls:// addresses, certificates).
      * Software: every worker runs the driver's adcs_sim path, or where that does not exist
        on its host, $ADCS_SIM (adcs_dask_worker sets it to its checkout's build). The base
        configuration travels with the tasks (a task of its own, computed again if the
        workers holding it are lost); each worker thread writes it once into a slot in its
        Dask worker directory and then only each run's overrides file. The driver compares
        the SHA-256 of the adcs_sim each worker ran with its own and stores a mismatching
        run as an engine failure.
      * Results stay in the driver: only it writes DIR/campaign.sqlite.
"""

import concurrent.futures
import logging
import os
import queue
import time

from . import runner
from .errors import CampaignError

ENGINE_WAIT_S = 120.0  # a Dask campaign's patience without a worker or a scheduler
WATCH_S = 1.0  # how often a Dask campaign asks the scheduler for its workers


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
    """Runs as Dask tasks. An outcome that is not a result of the run (the task raised on the
    worker, e.g. an ImportError; Dask gave up after its workers died; the scheduler went
    away; no worker for wait_s) comes back as runner.engine_outcome with the reason."""
    name = 'dask'

    def __init__(self, scheduler=None, workers=None, scratch=None, wait_s=ENGINE_WAIT_S,
                 log=None):
        try:
            import distributed
        except ImportError:
            raise CampaignError('--cluster/--scheduler need Dask distributed '
                                '(Debian: python3-distributed)')
        self._distributed, self._cluster, self._client = distributed, None, None
        self.wait_s, self._log = wait_s, log or (lambda msg: None)
        self._pending, self._base, self.seen = {}, None, set()
        if scheduler is None:  # its worker directories under DIR/.scratch, removed at the end
            self._cluster = distributed.LocalCluster(
                n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                processes=True, host='127.0.0.1', dashboard_address=None,
                silence_logs=40, local_directory=scratch and os.path.join(scratch, 'dask'))
        self.address = scheduler or self._cluster.scheduler_address
        try:
            self._client = distributed.Client(self.address, timeout=30)
        except (OSError, TimeoutError) as e:
            self.close()
            raise CampaignError('--scheduler %s: cannot connect: %s' % (self.address, e))

    def describe(self):
        """The cluster and its workers: those connected now and those that have been."""
        self.seen.update(self._workers() or ())
        kind = 'local Dask cluster' if self._cluster else 'Dask cluster'
        return '%s at %s, %d workers' % (kind, self.address, len(self.seen))

    def _workers(self):
        """The scheduler's workers (address -> info), or None if it does not answer (not
        asked while the client reconnects: that would wait for the connect timeout)."""
        if self._client.status != 'running':
            return None
        try:
            return self._client.scheduler_info()['workers']
        except Exception:  # connection lost or closed: the client's status says which
            return None

    def run(self, tasks, base_files):
        """Yield runner outcomes as the runs finish (engine outcomes for those that cannot)."""
        watch = _Watch(self, self._log)
        reason = watch.wait_for_workers()
        if reason:
            for t in tasks:
                yield runner.engine_outcome(t['run_id'], reason)
            return
        done = queue.Queue()
        # The base configuration as a task of its own (not scattered data): if the workers
        # holding it are lost, the scheduler computes it again on the others.
        self._base = self._client.submit(dict, base_files, pure=False,
                                         key='adcs-base-' + os.urandom(8).hex())
        for t in tasks:
            fut = self._client.submit(runner.execute, t, self._base, pure=False,
                                      key='adcs-run-%d-%s' % (t['run_id'], os.urandom(4).hex()))
            self._pending[fut.key] = (t['run_id'], fut)
            fut.add_done_callback(done.put)
        while self._pending:
            try:
                fut = done.get(timeout=WATCH_S)
            except queue.Empty:
                fut = None
            reason = watch.reason()
            if reason:
                for run_id, _ in list(self._pending.values()):
                    yield runner.engine_outcome(run_id, reason)
                self._cancel()
                return
            entry = self._pending.pop(fut.key, None) if fut is not None else None
            if entry is not None:
                outcome = self._outcome(entry[0], fut)
                fut.release()
                yield outcome

    def _outcome(self, run_id, fut):
        if fut.status == 'cancelled':
            return runner.engine_outcome(run_id, 'Dask: the connection to the scheduler %s '
                                         'was lost (its runs were cancelled)' % self.address)
        try:  # finished; or lost since (its worker died first) and computed again
            return fut.result(timeout=self.wait_s)
        except Exception as e:  # raised on the worker, or Dask gave up on it
            return runner.engine_outcome(run_id, 'Dask: ' + _exception_text(e))

    def _cancel(self):
        futures = [f for _, f in self._pending.values()] + [f for f in (self._base,) if f]
        self._pending, self._base = {}, None
        if futures and self._client is not None and self._client.status == 'running':
            self._client.cancel(futures)

    def close(self, interrupted=False):
        if self._client is not None:
            self._cancel()
            # A client whose scheduler is gone (reported as such) logs the cancelled
            # reconnection's traceback as it closes.
            lost = self._client.status != 'running'
            if lost:
                logging.disable(logging.CRITICAL)
            try:
                self._client.close()
            finally:
                if lost:
                    logging.disable(logging.NOTSET)
        if self._cluster is not None:
            self._cluster.close()


class _Watch(object):
    """The cluster's health while runs are pending: logs workers joining and leaving, and
    says why the pending runs cannot run (no worker, or no scheduler, for wait_s)."""

    def __init__(self, engine, log):
        self.engine, self.log = engine, log
        self.known, self.since, self.checked = None, time.monotonic(), 0.0

    def wait_for_workers(self):
        if not self.engine._workers():
            self.log('waiting up to %.0f s for a Dask worker at %s'
                     % (self.engine.wait_s, self.engine.address))
        while True:
            workers = self.engine._workers()
            if workers:
                self.known, self.since = set(workers), None
                return None
            if time.monotonic() - self.since >= self.engine.wait_s:
                return self._text(workers)
            time.sleep(0.5)

    def reason(self):
        """None while a worker is connected (or was within wait_s), else the reason; asks
        the scheduler at most every WATCH_S."""
        if time.monotonic() - self.checked < WATCH_S:
            return None
        self.checked = time.monotonic()
        workers = self.engine._workers()
        if workers is not None:
            self._report(set(workers))
        if workers:
            self.since = None
            return None
        self.since = self.since or time.monotonic()
        return self._text(workers) if time.monotonic() - self.since >= self.engine.wait_s \
            else None

    def _report(self, now):
        self.engine.seen.update(now)
        for w in sorted(self.known - now):
            self.log('Dask worker %s left (%d connected); Dask reruns its runs elsewhere'
                     % (w, len(now)))
        for w in sorted(now - self.known):
            self.log('Dask worker %s joined (%d connected)' % (w, len(now)))
        self.known = now

    def _text(self, workers):
        if workers is None:
            return ('Dask: the scheduler %s did not answer for %.0f s (status %s)'
                    % (self.engine.address, self.engine.wait_s, self.engine._client.status))
        return ('Dask: no worker connected to the scheduler %s for %.0f s (--engine-wait); '
                'start workers with scripts/adcs_dask_worker %s'
                % (self.engine.address, self.engine.wait_s, self.engine.address))


def _exception_text(e):
    """An exception from the cluster as a reason, with what to do about the usual ones."""
    if isinstance(e, ImportError):
        return ('%s: %s on a worker (start the workers with scripts/adcs_dask_worker: it puts '
                'adcs_campaign on their PYTHONPATH)' % (type(e).__name__, e))
    if type(e).__name__ == 'KilledWorker':
        return ('KilledWorker: its workers died %d times while running it, the last %s '
                '(Dask gave up on it; rerun it locally with `adcs_campaign rerun`)'
                % (e.allowed_failures, getattr(e.last_worker, 'address', e.last_worker)))
    return '%s: %s' % (type(e).__name__, e)


def make_engine(workers=None, cluster=None, scheduler=None, scratch=None,
                engine_wait=ENGINE_WAIT_S, log=None):
    if scheduler:
        return DaskEngine(scheduler=scheduler, wait_s=engine_wait, log=log)
    if cluster == 'local':
        return DaskEngine(workers=workers, scratch=scratch, wait_s=engine_wait, log=log)
    if cluster is not None:
        raise CampaignError("--cluster: only 'local' is supported, got %r" % cluster)
    return EmbeddedEngine(workers)
