"""Run independent jobs on local processes or on a Dask cluster, with retries and progress.

Each job must be deterministic given its arguments (the callers spawn seeds per job), so the
results are identical, bit for bit, whichever process or machine runs them. Results are
yielded as ``(index, result)`` in the order jobs finish, so callers can save each one as it
arrives (and resume from what they saved).

* ``scheduler=None``: a local process pool (``workers`` processes, all cores by default; 1 runs
  in this process). A worker that dies (the pool breaks) is replaced and its unfinished jobs
  are resubmitted. A process with threads (a Jupyter kernel's, Dask's) has its workers forked
  by a forkserver (spawned where there is none) that loads gearlab's kernels once, never from
  itself; a script with no thread of its own forks them itself (a script that starts threads
  before its jobs runs them under ``if __name__ == "__main__":``, as its workers import it).
* ``scheduler="local"``: an embedded Dask ``LocalCluster`` with ``workers`` worker processes.
* ``scheduler="tcp://host:8786"`` or a ``distributed.Client``: an existing Dask cluster. Its
  workers run gearlab's jobs some 20 % faster when started without Dask's default
  ``MALLOC_TRIM_THRESHOLD_`` (``distributed.nanny.pre-spawn-environ``), as the embedded one is.

A job that fails or is lost is retried up to ``retries`` times, and each retry is reported
with a ``RuntimeWarning``.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import warnings
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from typing import Callable, Iterator, Sequence

__all__ = ["run_jobs", "progress_bar"]


def progress_bar(total: int, done: int = 0, what: str = "runs") -> Callable[[int, int], None]:
    """What ``progress=True`` shows: a ``tqdm.auto`` bar (a widget in a notebook, text on
    stderr elsewhere), as a callable ``(done, total)`` that closes the bar when all are done.

    Parameters
    ----------
    total : int
        Jobs in all.
    done : int
        Jobs already done (read back from a checkpoint).
    what : str
        What is counted.
    """
    from tqdm.auto import tqdm

    bar = tqdm(total=total, initial=done, unit=" " + what.rstrip("s"), desc=f"gearlab {what}", leave=True)

    def update(n: int, of: int) -> None:
        bar.update(n - bar.n)
        if n >= of:
            bar.close()
    update.bar = bar
    return update


def _die_with_parent(owner: int) -> None:
    """Pool worker initializer: end this worker when ``owner`` (the process that started the
    pool) dies, even by SIGKILL, instead of lingering with its memory. Nothing else would tell it:
    it holds both ends of its own queues, and its parent is the forkserver, which in turn lives
    as long as a worker does. A daemon thread waits for the owner (on a pidfd where there is one)."""
    import select
    import threading
    import time

    def watch():
        try:
            select.select([os.pidfd_open(owner)], [], [])      # readable once it has ended
        except (AttributeError, OSError):                     # no pidfds here (or it is gone already)
            try:
                while True:
                    os.kill(owner, 0)
                    time.sleep(0.5)
            except OSError:
                pass
        os._exit(1)

    threading.Thread(target=watch, name="gearlab-owner-watch", daemon=True).start()


def _context() -> multiprocessing.context.BaseContext:
    """The local pools' start method: a fork of a process with threads can hold a lock one of them
    had taken, and hang, so a process with threads (a Jupyter kernel, Dask's client) forks its
    workers from a forkserver (preloading :mod:`gearlab._preload`), which has none; a process with
    no other thread (a script) forks them itself, so that its workers need not import the script
    again (a script's three lines need no ``if __name__ == "__main__":``)."""
    import threading
    if threading.active_count() == 1 and "fork" in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("fork")
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["gearlab._preload"])
    return context


def _local(fn, jobs: dict, workers: int, retries: int) -> Iterator:
    attempts = Counter()
    while jobs:
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=_context(), initializer=_die_with_parent,
                                   initargs=(os.getpid(),))
        futures = {pool.submit(fn, job): i for i, job in jobs.items()}
        try:
            for future in as_completed(futures):
                i = futures[future]
                try:
                    result = future.result()
                except BrokenProcessPool:
                    raise
                except Exception as exc:
                    attempts[i] += 1
                    if attempts[i] > retries:
                        raise
                    warnings.warn(f"job {i} failed ({type(exc).__name__}: {exc}); retrying",
                                  RuntimeWarning, stacklevel=2)
                    continue
                del jobs[i]
                yield i, result
        except BrokenProcessPool:
            for i in jobs:
                attempts[i] += 1
                if attempts[i] > retries:
                    raise RuntimeError(f"job {i} was lost with its worker {attempts[i]} times; giving up") from None
            warnings.warn(f"a worker process died; resubmitting {len(jobs)} unfinished jobs",
                          RuntimeWarning, stacklevel=2)
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


def _dask(fn, jobs: dict, scheduler, workers: int, retries: int) -> Iterator:
    import dask
    from distributed import Client, LocalCluster, as_completed as dask_completed

    owned = []
    if isinstance(scheduler, Client):
        client = scheduler
    elif scheduler == "local":
        # Dask sets MALLOC_TRIM_THRESHOLD_ in its workers to hand freed memory back to the system
        # at once, which also fixes glibc's mmap threshold: every array of a realisation is then
        # mapped and faulted in afresh (measured 20-25 % slower than a plain process); gearlab's
        # jobs keep little memory, so the embedded cluster's workers run without it
        with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
        client = Client(cluster)
        owned = [client, cluster]
    else:
        client = Client(scheduler)
        owned = [client]
    try:
        indices = list(jobs)
        futures = client.map(fn, [jobs[i] for i in indices], retries=retries, pure=False)
        where = {f.key: i for f, i in zip(futures, indices)}
        for future in dask_completed(futures):
            yield where[future.key], future.result()
    finally:
        for thing in owned:
            thing.close()


def run_jobs(fn: Callable, jobs: Sequence, workers: int | None = None,
             progress: bool | Callable[[int, int], None] = False, *, scheduler=None,
             retries: int = 2, skip=()) -> Iterator:
    """Yield ``(index, fn(job))`` for each job as it finishes (see the module doc).

    Parameters
    ----------
    fn : callable
        A module-level function (it is sent to other processes).
    jobs : sequence
    workers : int, optional
        Processes (local pool or embedded cluster); all cores by default.
    progress : bool or callable
        True for a :func:`progress_bar` (tqdm: a widget in a notebook, text elsewhere),
        or a callable ``(done, total)``.
    scheduler : None, "local", str or distributed.Client
        Where to run.
    retries : int
        How many times a failed or lost job is tried again.
    skip : collection of int
        Indices already done (for example read back from a checkpoint); not run again.
    """
    workers = (os.cpu_count() or 1) if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r} is out of range: must be an integer >= 1")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries = {retries!r} is out of range: must be an integer >= 0")
    todo = {i: job for i, job in enumerate(jobs) if i not in set(skip)}
    total, done = len(jobs), len(jobs) - len(todo)
    own = progress_bar(total, done) if progress is True else None
    report = own or progress or None
    if scheduler is not None:
        results = _dask(fn, todo, scheduler, workers, retries)
    elif workers == 1:
        results = ((i, fn(job)) for i, job in todo.items())
    else:
        results = _local(fn, todo, workers, retries)
    try:
        for i, result in results:
            yield i, result                      # the caller keeps (saves) it first …
            done += 1
            if report:                           # … so progress counts only results in hand
                report(done, total)
    finally:
        if own is not None:
            own.bar.close()
