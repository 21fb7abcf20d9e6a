"""Latency from a student's Check to the instructor's screen over a long class log.

Run: ``.venv/bin/python benchmarks/bench_classview.py [--rows 1000000] [--url postgresql://…]``.
A log of ``--rows`` attempts (1000 students, 50 questions, earlier rounds included) is made, the
instructor's :class:`gearlab.ui.classview.ClassView` follows it at its shipped interval, and a
student's log (another connection, as a kernel has) records an answer to the question on screen;
the time until the view's bars show it is the latency (the page then draws what it is sent, a few
ms more). Printed: the view's first read, one full re-read of the log (what the view did on each
refresh before it read increments), and the latency's median, 95th percentile and maximum.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time

from gearlab import classroom
from gearlab.ui.classview import ClassView

STUDENTS, QUESTIONS = 1000, 50


def fill(log: classroom.ClassLog, rows: int, tag: str) -> None:
    """``rows`` attempts, written in large transactions (not through the queue: this is set-up)."""
    batch = []
    for i in range(rows):
        batch.append({"attempt": f"{tag}-{i}", "student": f"s{(i // QUESTIONS) % STUDENTS:04d}",
                      "question": f"exercise:e{i % QUESTIONS:02d}", "answer": f"{(i * 7919) % 97 / 10:.1f}",
                      "correct": i % 3 == 0, "at": time.time() + i * 1e-3})
        if len(batch) == 50_000:
            log._write(batch)
            batch = []
    if batch:
        log._write(batch)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--url", help="a postgresql:// URL of an empty database (default: a SQLite file)")
    args = parser.parse_args()
    if args.rows < 1 or args.trials < 1:
        parser.error("--rows and --trials must be >= 1")
    folder = tempfile.mkdtemp(prefix="gearlab-bench-classview-")
    url = args.url or os.path.join(folder, "class.sqlite")
    log = classroom.connect(url, spool=folder)
    t0 = time.perf_counter()
    fill(log, args.rows // 2, "first")
    for q in range(QUESTIONS):                 # a second vote on every question: half the log is old rounds
        log.reset(f"exercise:e{q:02d}")
    fill(log, args.rows - args.rows // 2, "second")
    print(f"log of {args.rows} attempts made in {time.perf_counter() - t0:.1f} s ({'PostgreSQL' if args.url else 'SQLite'})")

    t0 = time.perf_counter()
    log.tally()
    print(f"one full re-read of the log (the view's refresh before it read increments): {time.perf_counter() - t0:.2f} s")

    t0 = time.perf_counter()
    view = ClassView(classroom.ClassLog(url, spool=folder))
    while "Reading the class log" in view.heading.value:
        time.sleep(0.01)
    print(f"the view's first read: {time.perf_counter() - t0:.2f} s (interval {view.interval} s)")
    view.question.value = "exercise:e07"
    student = classroom.ClassLog(url, spool=folder)
    latencies = []
    try:
        for trial in range(args.trials):
            answer = f"trial answer {trial}"
            sent = time.perf_counter()
            student.record(f"bench{trial}", "exercise:e07", answer, False, attempt=f"trial-{trial}")
            while answer not in view.bars.value:
                time.sleep(0.002)
            latencies.append(time.perf_counter() - sent)
            time.sleep(0.137)                  # answers at times unrelated to the view's reads
    finally:
        view.close()
        student.close()
        log.close()
        shutil.rmtree(folder, ignore_errors=True)
    latencies.sort()
    p95 = latencies[min(len(latencies) - 1, round(0.95 * (len(latencies) - 1)))]
    print(f"Check -> instructor's screen over {args.rows} rows, {args.trials} answers: median "
          f"{statistics.median(latencies) * 1000:.0f} ms, p95 {p95 * 1000:.0f} ms, max {latencies[-1] * 1000:.0f} ms")


if __name__ == "__main__":
    main()
