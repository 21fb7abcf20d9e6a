"""Run independent jobs on local processes, in order, with optional progress.

Each job must be deterministic given its arguments (seeds are spawned per job by the callers),
so results are identical whichever process runs them.
"""

from __future__ import annotations

import os
import sys
from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Iterator, Sequence

__all__ = ["run_jobs", "text_progress"]


def text_progress(done: int, total: int, what: str = "runs") -> None:
    """A text progress bar on stderr."""
    width = 30
    filled = width * done // total
    sys.stderr.write(f"\r  [{'#' * filled}{'.' * (width - filled)}] {done}/{total} {what}")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def run_jobs(fn: Callable, jobs: Sequence, workers: int | None = None,
             progress: bool | Callable[[int, int], None] = False) -> Iterator:
    """Yield ``fn(job)`` for each job, in order, on ``workers`` processes (all cores by default;
    1 runs here). ``progress`` is True for a text bar or a callable ``(done, total)``."""
    workers = (os.cpu_count() or 1) if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r} is out of range: must be an integer >= 1")
    report = text_progress if progress is True else (progress or None)
    if workers == 1:
        results, executor = map(fn, jobs), None
    else:
        executor = ProcessPoolExecutor(max_workers=workers)
        results = executor.map(fn, jobs, chunksize=max(1, len(jobs) // (8 * workers)))
    try:
        for i, result in enumerate(results):
            if report:
                report(i + 1, len(jobs))
            yield result
    finally:
        if executor is not None:
            executor.shutdown(cancel_futures=True)
