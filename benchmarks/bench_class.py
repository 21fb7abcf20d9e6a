"""A class of twenty answering at once: the class log's writes, the class view's latency and the
log's size per thousand attempts, on SQLite and on PostgreSQL.

Run: ``.venv/bin/python benchmarks/bench_class.py [--students 20] [--rounds 5] [--burst 500]``.
Twenty student processes (a kernel each, each with its own connection to the log and its own
writer thread) answer exercise ``mesh-frequency-3000`` with variants on, each through the question
widget's own ``submit`` (judged, then recorded by :mod:`gearlab.classroom`), all at the same
moment (a barrier): ``--rounds`` Checks each, then a burst of ``--burst`` answers each as fast as
they come (past the widget's 30-a-minute cap, which a page meets: the log's capacity). The
instructor's :class:`gearlab.ui.classview.ClassView` follows the log at its shipped interval in
this process. Printed per database: the time from a Check until its row is in the log and until
the instructor's view shows it (median and 95th percentile), the burst's rate, and the log's
size per thousand attempts (SQLite: the file's pages once its write-ahead log is folded in;
PostgreSQL: ``pg_total_relation_size`` of the attempts table, its indexes included).
"""

from __future__ import annotations

import argparse
import hashlib
import multiprocessing as mp
import os
import pathlib
import random
import shutil
import statistics
import sys
import tempfile
import time
import uuid

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))  # the serving helpers
from serving import start_postgres  # noqa: E402

from gearlab import classroom, variants  # noqa: E402
from gearlab.lessons import exercise_for  # noqa: E402
from gearlab.ui.classview import ClassView  # noqa: E402
from gearlab.ui.question import Question  # noqa: E402

EXERCISE = "mesh-frequency-3000"
COURSE = variants.Course(enabled=True, salt="bench-class")


def _students(n: int, rounds: int) -> dict[str, list[str]]:
    """``n`` pseudonyms (as :func:`gearlab.classroom.identify` makes them) → the answer each
    types in each round: off by 1 %, 2 %, … of their own variant's, the last one right. The
    answers are all different, so the view's bars tell each student's apart."""
    chosen, seen, i = {}, set(), 0
    while len(chosen) < n:
        name = "s-" + hashlib.sha256(f"bench{i}".encode()).hexdigest()[:16]
        i += 1
        right = exercise_for(EXERCISE, name, COURSE)[0].answer()
        answers = [f"{right * (1 + 0.01 * (rounds - 1 - r)):.6g} Hz" for r in range(rounds)]
        if not seen & set(answers):
            chosen[name] = answers
            seen |= set(answers)
    return chosen


def _percentile(values: list[float], q: float) -> float:
    values = sorted(values)
    return values[min(len(values) - 1, round(q * (len(values) - 1)))]


def _student(name: str, answers: list[str], burst: int, barrier, out) -> None:
    """One student's kernel: the question widget, a Check at each barrier, then the burst."""
    widget = Question(EXERCISE, "Exercise 1.2.")
    log = classroom.from_environment()
    for answer in answers:
        barrier.wait()
        checked = time.time()
        widget.submit(answer, attempt=uuid.uuid4().hex[:12], student=name)
        log.settle()
        out.put((name, answer, checked, time.time()))
    barrier.wait()
    started = time.time()
    for k in range(burst):
        widget.submit(f"{k} Hz", attempt=uuid.uuid4().hex[:12], student=name)
    log.settle()
    out.put((name, "burst", started, time.time()))
    barrier.wait()
    log.close()


def _size(url: str, kind: str) -> int:
    """The log's bytes on disk now (see the module doc)."""
    if kind == "sqlite":
        import sqlite3
        with sqlite3.connect(url) as db:
            pages, size = db.execute("PRAGMA page_count").fetchone()[0], db.execute("PRAGMA page_size").fetchone()[0]
        return pages * size
    import psycopg
    with psycopg.connect(url) as db:
        return db.execute("SELECT pg_total_relation_size('attempts')").fetchone()[0]


def _count(url: str) -> int:
    log = classroom.connect(url)
    try:
        return log._execute("SELECT count(*) FROM attempts")[0][0]
    finally:
        log.close()


def run(url: str, kind: str, students: int, rounds: int, burst: int) -> None:
    class_ = _students(students, rounds)
    classroom.connect(url).close()                             # the tables, made once
    context = mp.get_context("fork")                           # each student's kernel: this process's imports
    barrier, out = context.Barrier(students + 1, timeout=300), context.Queue()
    procs = [context.Process(target=_student, args=(name, answers, burst, barrier, out), daemon=True)
             for name, answers in class_.items()]
    for p in procs:
        p.start()
    view = ClassView(classroom.ClassLog(url))                  # at its shipped interval
    written, shown, first = [], [], []
    pause = random.Random(0)
    try:
        for r in range(rounds):
            time.sleep(pause.uniform(0, view.interval))      # Checks at times unrelated to the view's reads
            barrier.wait()
            pending, got = {}, 0                               # answer → when it was checked
            while got < students or pending:
                while got < students and not out.empty():
                    _, answer, checked, done = out.get()
                    pending[answer], got = checked, got + 1
                    (first if r == 0 else written).append(done - checked)
                bars, now = view.bars.value, time.time()
                for answer in [a for a in pending if f">{a}</td>" in bars]:
                    shown.append(now - pending.pop(answer))
                time.sleep(0.002)
        before, rows_before = _size(url, kind), _count(url)
        barrier.wait()
        ends = [out.get(timeout=300) for _ in range(students)]
        took = max(e[3] for e in ends) - min(e[2] for e in ends)
        after, rows_after = _size(url, kind), _count(url)
        barrier.wait()
    finally:
        view.close()
        for p in procs:
            p.join(30)
            if p.is_alive():
                p.kill()
    name = "SQLite" if kind == "sqlite" else "PostgreSQL"
    later = f"median {statistics.median(written) * 1000:.0f} ms, p95 {_percentile(written, 0.95) * 1000:.0f} ms" \
        if written else "-"
    print(f"{name}: {students} students, {rounds} Checks each at once: Check -> in the log: the first (each "
          f"kernel connecting) median {statistics.median(first) * 1000:.0f} ms, max {max(first) * 1000:.0f} ms, "
          f"the later ones {later}; "
          f"-> the instructor's view (interval {view.interval:g} s) median {statistics.median(shown) * 1000:.0f} ms, "
          f"p95 {_percentile(shown, 0.95) * 1000:.0f} ms, max {max(shown) * 1000:.0f} ms")
    added = rows_after - rows_before
    print(f"{name}: a burst of {added} attempts ({students} x {burst} at once) in the log in {took:.2f} s "
          f"({added / took:.0f} attempts/s); the log's size {(after - before) / added * 1000 / 1024:.0f} KiB "
          f"per thousand attempts ({after / 1024:.0f} KiB for {rows_after})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=20)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--burst", type=int, default=500)
    parser.add_argument("--only", choices=("sqlite", "postgresql"), help="one database (default: both)")
    args = parser.parse_args()
    if args.students < 1 or args.rounds < 1 or args.burst < 1:
        parser.error("--students, --rounds and --burst must be >= 1")
    folder = tempfile.mkdtemp(prefix="gearlab-bench-class-")
    os.environ[classroom.SPOOL_ENVIRONMENT] = os.path.join(folder, "spool")
    os.environ[variants.ENABLE_ENVIRONMENT], os.environ[variants.SALT_ENVIRONMENT] = "on", COURSE.salt
    try:
        for kind in ("sqlite", "postgresql"):
            if args.only not in (None, kind):
                continue
            stop = None
            if kind == "sqlite":
                url = os.path.join(folder, "class.sqlite")
            else:
                url, stop = start_postgres()
            os.environ[classroom.ENVIRONMENT] = url
            try:
                # each database's class from a process with no threads yet: its students fork from it
                one = mp.get_context("fork").Process(target=run, args=(url, kind, args.students, args.rounds, args.burst))
                one.start()
                one.join()
            finally:
                if stop:
                    stop()
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
