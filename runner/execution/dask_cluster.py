"""The Dask executor: chunks as tasks on a user's scheduler or on a quiet LocalCluster of our own."""

from __future__ import annotations

from typing import Callable, Iterator

from .local_pool import forkserver_context
from .records import CaseRecord
from .tasks import CaseTask
from .worker import failed_record, run_chunk

WAIT_FOR_WORKERS_S = 120  # a scheduler without workers: wait this long for the first, then say so

#: Dask settings for the LocalCluster the runner starts (a user's --scheduler keeps its own). Its
#: dashboard is off, so the workers' statistical profiler (a stack sample every 10 ms) and the
#: system monitors (every 500 ms) feed nothing; the event-loop tick (a blocked-loop diagnostic,
#: every 20 ms in each server), the nannies' memory checks (100 ms) and work stealing (queued root
#: tasks go to whichever worker is free anyway) are slowed or off. With as many workers as cores
#: the parent process and the workers' helper threads take their CPU from the workers: idle, these
#: settings cut it from ~3 % of a core in the parent and ~2 % per worker to under 1 % each
#: (benchmarks/bench_dask.py and BENCHMARKS.md for the effect on a sweep). The workers fork from
#: the runner's preloaded forkserver instead of spawning: they start in ~0.1 s, and a case costs
#: ~6 % less CPU in them than in a spawned worker that imports the runner once it is running
#: (measured, not explained: BENCHMARKS.md (b)).
QUIET_LOCAL_CLUSTER = {"distributed.worker.multiprocessing-method": "forkserver",
                       "distributed.worker.profile.enabled": False,
                       "distributed.admin.system-monitor.interval": "2s",
                       "distributed.admin.tick.interval": "1s",
                       "distributed.worker.memory.monitor-interval": "1s",
                       "distributed.scheduler.work-stealing": False}


def start_local_cluster(workers: int):
    """A Dask LocalCluster of ``workers`` single-threaded worker processes, configured quietly."""
    import dask
    from dask.distributed import LocalCluster

    forkserver_context()  # the nannies start their workers from it (QUIET_LOCAL_CLUSTER's method)
    with dask.config.set(QUIET_LOCAL_CLUSTER):  # read when the servers start; nannies pass it on
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)


def run_dask(chunks: list[list[CaseTask]], workers: int, scheduler: str | None,
             store_mode: str = "auto", on_mode: Callable[[str, str], None] | None = None) -> Iterator[CaseRecord]:
    """Chunks as Dask tasks on a scheduler (``scheduler``) or on a LocalCluster the runner starts.

    Before the first case: the workers' environment is checked against the client's
    (``env_check``), the FMUs the cases need are shipped to them (``fmu_transfer``) and the
    store mode is chosen (``store_modes``: the workers write into the shared results folder,
    or return each chunk's files to the client, which writes them; with a URL --out they write into
    the object store); ``on_mode(mode, why)`` is told the mode chosen."""
    if not chunks:
        return
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise RuntimeError("the dask executor needs the [dask] extra: pip install 'compliant-joint[dask]'") from None
    from .env_check import check_workers, guarded, environment
    from .fmu_transfer import upload_fmus
    from .store_modes import check_shared, choose_mode, run_chunk_returning, store_returned

    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        from ..interrupts import deferring_interrupts

        with deferring_interrupts():  # a Ctrl-C now would leave a half-built cluster behind
            cluster = start_local_cluster(workers)
        client = Client(cluster)
    try:
        try:
            client.wait_for_workers(1, timeout=WAIT_FOR_WORKERS_S)
        except TimeoutError:
            raise RuntimeError(f"no Dask worker connected to {scheduler} within {WAIT_FOR_WORKERS_S} s") from None
        check_workers(client)
        upload_fmus(client, [t for c in chunks for t in c])
        mode, why = choose_mode(client, chunks[0][0].root, store_mode)
        print(f"dask: store mode {mode} ({why})", flush=True)
        if on_mode is not None:
            on_mode(mode, why)
        run = run_chunk if mode == "shared" else run_chunk_returning
        futures = client.map(guarded, [run] * len(chunks), [environment()] * len(chunks), chunks, pure=False)
        index = {f.key: c for f, c in zip(futures, chunks)}
        completed = as_completed(futures)
        del futures  # as_completed holds each future until it is yielded: a result is freed once stored
        for fut in completed:
            try:
                result = fut.result()
            except Exception as exc:  # includes a worker killed mid-task (KilledWorker)
                result = [failed_record(task, f"dask task failed: {type(exc).__name__}: {exc}")
                          for task in index[fut.key]]
            finally:
                fut.release()
            chunk = index[fut.key]
            if isinstance(result, list):  # shared mode, or the failed records of a lost task
                yield from check_shared(result, chunk)
            else:
                yield from store_returned(result, chunk)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
