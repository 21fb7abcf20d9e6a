"""The class log behind the instructor's live view: every prediction and exercise attempt a
student makes in a lesson page, kept with a pseudonymous student id, so that the instructor sees
at once what the class predicted and how many got an exercise right (peer instruction).

Nothing is recorded unless a log is configured: set ``GEARLAB_CLASS_LOG`` on the server to a
SQLite file (one file on the server; many kernels may write to it at once) or to a
``postgresql://`` URL when the class spans machines. The lesson widgets (:mod:`gearlab.ui.question`)
write to it; the instructor's page (``apps/class.ipynb``, :class:`gearlab.ui.classview.ClassView`)
reads it. Students' pages are never sent anything from it.

Each attempt carries an id made by the student's page and kept there with the answer, so an
answer sent again (the page replays its answers to a new kernel, e.g. after the old one was
killed mid-write) is recorded once: a write is one transaction, and a repeated id is ignored.

Example::

    log = gearlab.classroom.connect("class.sqlite")
    log.record("ana", "prediction:speed_doubles", "+12 dB", correct=False, attempt="a1")
    log.tally()["prediction:speed_doubles"].answers     # {'+12 dB': 1}
    log.reset("prediction:speed_doubles")               # a second vote starts from nothing
    log.export_csv("class.csv")
"""

from __future__ import annotations

import csv
import datetime as _dt
import os
import re
import sqlite3
import threading
import time
import uuid
from collections import Counter
from dataclasses import dataclass, field
from typing import IO

__all__ = ["ClassLog", "Tally", "connect", "from_environment", "ENVIRONMENT", "student_id"]

#: the environment variable naming the class log of a server (a path or a URL)
ENVIRONMENT = "GEARLAB_CLASS_LOG"
#: the longest answer, student id or question name kept, characters
MAX_TEXT = 200
#: how long a writer waits for another kernel's write to the SQLite file to finish, s
BUSY_TIMEOUT = 30.0

_ID = re.compile(r"[A-Za-z0-9_.@-]{1,64}")

_SCHEMA = (
    """CREATE TABLE IF NOT EXISTS attempts (
           attempt TEXT PRIMARY KEY, student TEXT NOT NULL, question TEXT NOT NULL,
           answer TEXT NOT NULL, correct INTEGER, round INTEGER NOT NULL, at DOUBLE PRECISION NOT NULL)""",
    "CREATE INDEX IF NOT EXISTS attempts_question ON attempts (question, round)",
    "CREATE TABLE IF NOT EXISTS rounds (question TEXT PRIMARY KEY, round INTEGER NOT NULL)",
)
_RECORD = """INSERT INTO attempts (attempt, student, question, answer, correct, round, at)
             SELECT ?, ?, ?, ?, ?, COALESCE((SELECT round FROM rounds WHERE question = ?), 0), ?
             WHERE true ON CONFLICT (attempt) DO NOTHING"""
_RESET = """INSERT INTO rounds (question, round) VALUES (?, 1)
            ON CONFLICT (question) DO UPDATE SET round = rounds.round + 1"""
_CURRENT = """SELECT a.question, a.student, a.answer, a.correct, a.round FROM attempts a
              LEFT JOIN rounds r ON r.question = a.question
              WHERE a.round = COALESCE(r.round, 0) ORDER BY a.at, a.attempt"""
_ALL = "SELECT at, student, question, round, answer, correct, attempt FROM attempts ORDER BY at, attempt"


@dataclass(frozen=True)
class Tally:
    """What the class answered to one question in its current round.

    Attributes
    ----------
    question : str
        ``"prediction:NAME"`` or ``"exercise:NAME"``.
    round : int
        0 for the first vote, 1 after the first :meth:`ClassLog.reset`, …
    answers : dict of str to int
        Each student's latest answer (trimmed, as typed), with how many students gave it, most
        given first.
    students : int
        Students who answered.
    right : int
        Students with at least one right answer (for a prediction: whose latest one agrees with
        the model, where the model gives one).
    """

    question: str
    round: int
    answers: dict[str, int] = field(default_factory=dict)
    students: int = 0
    right: int = 0

    @property
    def share_right(self) -> float:
        """``right / students`` (0 when nobody answered yet)."""
        return self.right / self.students if self.students else 0.0


def _text(value: str, name: str) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a str, not {type(value).__name__}")
    return value.strip()[:MAX_TEXT]


def student_id(candidate: object = None) -> str:
    """The pseudonymous id an attempt is recorded under: the hub's user name where JupyterHub
    serves the page (``JUPYTERHUB_USER``), else ``candidate`` (the random id a student's page
    keeps) when it is a plain id of at most 64 letters, digits and ``_.@-``, else a fresh random
    one for this kernel.

    Parameters
    ----------
    candidate : object
        What the page sent.
    """
    hub = os.environ.get("JUPYTERHUB_USER")
    if hub:
        return hub[:64]
    if isinstance(candidate, str) and _ID.fullmatch(candidate):
        return candidate
    return _KERNEL_ID


_KERNEL_ID = "anon-" + uuid.uuid4().hex[:12]


class ClassLog:
    """A class log on SQLite or PostgreSQL (use :func:`connect`).

    Parameters
    ----------
    url : str
        A path to a SQLite file (made if missing), ``sqlite:///PATH``, or a ``postgresql://`` URL.

    Raises
    ------
    ValueError
        For a URL of another database, or a SQLite path whose folder does not exist.
    """

    def __init__(self, url: str):
        if not isinstance(url, (str, os.PathLike)) or not isinstance(url := os.fspath(url), str):
            raise TypeError(f"url must be a path or a str, not {type(url).__name__}")
        self.url = url = url.strip()
        self._lock = threading.Lock()
        if url.startswith(("postgresql://", "postgres://")):
            import psycopg
            self._db = psycopg.connect(url, autocommit=True)
            self._sql = lambda q: q.replace("?", "%s")
        elif "://" in url and not url.startswith("sqlite:///"):
            raise ValueError(f"class log url {url!r}: only a SQLite path (or sqlite:///PATH) or a "
                             "postgresql:// URL is understood")
        else:
            path = url.removeprefix("sqlite:///")
            folder = os.path.dirname(os.path.abspath(path))
            if not os.path.isdir(folder):
                raise ValueError(f"class log {path!r}: the folder {folder!r} does not exist")
            self._db = sqlite3.connect(path, timeout=BUSY_TIMEOUT, isolation_level=None,
                                       check_same_thread=False)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute(f"PRAGMA busy_timeout={int(BUSY_TIMEOUT * 1000)}")
            self._sql = lambda q: q
        for statement in _SCHEMA:
            self._execute(statement)

    def _execute(self, query: str, params: tuple = ()) -> list[tuple]:
        with self._lock:
            cur = self._db.cursor()
            cur.execute(self._sql(query), params)
            rows = cur.fetchall() if cur.description else []
            cur.close()
            return rows

    def record(self, student: str, question: str, answer: str, correct: bool | None,
               attempt: str | None = None, at: float | None = None) -> None:
        """Keep one attempt (once, however often the same ``attempt`` id is sent).

        Parameters
        ----------
        student : str
            The pseudonymous id (:func:`student_id`).
        question : str
            ``"prediction:NAME"`` or ``"exercise:NAME"``.
        answer : str
            As the student typed or chose it.
        correct : bool or None
            Whether it is right; None where there is no right answer (an open prediction).
        attempt : str, optional
            The attempt's id, made by the page; a fresh one if not given.
        at : float, optional
            When, s since the epoch (now if not given).
        """
        attempt = _text(attempt, "attempt") if attempt is not None else uuid.uuid4().hex
        question = _text(question, "question")
        self._execute(_RECORD, (attempt, _text(student, "student"), question, _text(answer, "answer"),
                                None if correct is None else int(bool(correct)), question,
                                time.time() if at is None else float(at)))

    def reset(self, question: str) -> int:
        """Start a new round of ``question`` (a second vote): its tally starts from nothing,
        the earlier rounds stay in the export.

        Parameters
        ----------
        question : str
            ``"prediction:NAME"`` or ``"exercise:NAME"``.

        Returns
        -------
        int
            The new round.
        """
        question = _text(question, "question")
        self._execute(_RESET, (question,))
        return self._execute("SELECT round FROM rounds WHERE question = ?", (question,))[0][0]

    def tally(self) -> dict[str, Tally]:
        """Every question's current round, by question (in the order they were first answered;
        a question whose new round nobody has answered yet comes last, with no answers)."""
        latest: dict[str, dict[str, str]] = {}
        right: dict[str, set[str]] = {}
        rounds: dict[str, int] = {}
        for question, student, answer, correct, rnd in self._execute(_CURRENT):
            latest.setdefault(question, {})[student] = answer
            rounds[question] = rnd
            if correct:
                right.setdefault(question, set()).add(student)
            elif question.startswith("prediction:"):
                right.get(question, set()).discard(student)      # a prediction counts as last given
        tallies = {q: Tally(q, rounds[q], dict(Counter(by.values()).most_common()), len(by),
                            len(right.get(q, ())))
                   for q, by in latest.items()}
        for question, rnd in self._execute("SELECT question, round FROM rounds ORDER BY question"):
            tallies.setdefault(question, Tally(question, rnd))        # a new round not answered yet
        return tallies

    def export_csv(self, destination: str | os.PathLike | IO[str]) -> int:
        """Write every attempt of every round, oldest first, as CSV (time in UTC, ISO 8601).

        Parameters
        ----------
        destination : path or text stream

        Returns
        -------
        int
            The number of attempts written.
        """
        rows = self._execute(_ALL)
        own = not hasattr(destination, "write")
        fh = open(destination, "w", newline="", encoding="utf-8") if own else destination
        try:
            out = csv.writer(fh)
            out.writerow(["time_utc", "student", "question", "round", "answer", "correct", "attempt"])
            for at, student, question, rnd, answer, correct, attempt in rows:
                when = _dt.datetime.fromtimestamp(at, _dt.timezone.utc).isoformat(timespec="milliseconds")
                out.writerow([when, student, question, rnd, answer,
                              "" if correct is None else bool(correct), attempt])
        finally:
            if own:
                fh.close()
        return len(rows)

    def close(self) -> None:
        """Close the connection."""
        with self._lock:
            self._db.close()


def connect(url: str | os.PathLike) -> ClassLog:
    """Open (and make, if new) the class log at ``url``: a SQLite path, ``sqlite:///PATH``, or a
    ``postgresql://`` URL. See :class:`ClassLog`."""
    return ClassLog(url)


_FROM_ENV: dict[str, ClassLog] = {}


def from_environment() -> ClassLog | None:
    """The class log named by ``GEARLAB_CLASS_LOG`` (opened once per process), or None when the
    variable is unset: then nothing is recorded."""
    url = os.environ.get(ENVIRONMENT, "").strip()
    if not url:
        return None
    if url not in _FROM_ENV:
        _FROM_ENV[url] = connect(url)
    return _FROM_ENV[url]
