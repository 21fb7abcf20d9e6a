"""The instructor's gradebook from the class log (:mod:`gearlab.classroom`): one row per student,
one column per exercise, in a layout Canvas's or Moodle's gradebook import takes; and the raw
attempt stream.

A student's score on an exercise is 1 when one of their first ``within`` attempts is right, the
``partial`` credit when a later one is, and 0 when none is. A student who revealed the worked
solution before their first right answer gets, after the course's rule (``reveal``), 0
(``"zero"``, the default: the answer was read, not found), at most the partial credit
(``"partial"``), or the score as if nothing had been revealed (``"ignore"``). Every attempt of
every round counts, oldest first (a second vote in class is more practice, not a fresh start).

The log is only read: a missing file, a file that is not a class log or a URL of another
database is refused with a :class:`ValueError` saying which (``gearlab gradebook`` exits 2).

Example::

    from gearlab import gradebook
    rows = gradebook.read_log("class.sqlite")
    gradebook.write_gradebook(rows, "grades.csv", layout="canvas", names=gradebook.load_names("names.csv"))
"""

from __future__ import annotations

import csv
import datetime as _dt
import os
import sqlite3
from dataclasses import dataclass
from typing import IO, Iterable

from .classroom import SOLUTION, _cell

__all__ = ["Attempt", "Scoring", "LAYOUTS", "NAME_COLUMNS", "ATTEMPT_COLUMNS", "read_log", "load_names",
           "scores", "write_gradebook", "write_attempts"]

#: the layouts :func:`write_gradebook` writes
LAYOUTS = ("canvas", "moodle")
#: the columns a names file may have besides ``student`` (each optional)
NAME_COLUMNS = ("name", "id", "sis_user_id", "sis_login_id", "section", "username", "idnumber", "email")
#: the columns of :func:`write_attempts`, in order
ATTEMPT_COLUMNS = ("time_utc", "student", "name", "kind", "question", "variant", "answer", "verdict", "slip",
                   "round", "attempt")
_REVEAL = ("zero", "partial", "ignore")


@dataclass(frozen=True)
class Attempt:
    """One row of the class log.

    Attributes
    ----------
    student : str
    question : str
        ``"exercise:NAME"``, ``"prediction:NAME"`` or ``"solution:NAME"`` (a reveal of the
        worked solution of exercise NAME).
    answer : str
    correct : bool or None
    round : int
    at : float
        s since the epoch.
    attempt : str
        The attempt's id.
    variant, slip : str
        The variant the student had, and the slip diagnosed ('' where none).
    """

    student: str
    question: str
    answer: str
    correct: bool | None
    round: int
    at: float
    attempt: str
    variant: str = ""
    slip: str = ""


@dataclass(frozen=True)
class Scoring:
    """How attempts become a score.

    Attributes
    ----------
    within : int
        A right answer within this many attempts scores 1.
    partial : float
        The credit of a right answer after them, in [0, 1].
    reveal : str
        A worked solution revealed before the first right answer: ``"zero"`` (the score is 0),
        ``"partial"`` (at most ``partial``) or ``"ignore"``.
    points : float
        What a score of 1 is worth in the gradebook (> 0).
    """

    within: int = 3
    partial: float = 0.5
    reveal: str = "zero"
    points: float = 1.0

    def __post_init__(self):
        if isinstance(self.within, bool) or not isinstance(self.within, int) or self.within < 1:
            raise ValueError(f"within = {self.within!r} attempts: it must be a whole number >= 1")
        if not 0 <= self.partial <= 1:
            raise ValueError(f"partial = {self.partial!r}: the partial credit must be in [0, 1]")
        if self.reveal not in _REVEAL:
            raise ValueError(f"reveal = {self.reveal!r}: it must be one of {', '.join(_REVEAL)}")
        if not self.points > 0:
            raise ValueError(f"points = {self.points!r}: it must be > 0")

    def score(self, attempts: list[Attempt], revealed_at: float | None) -> float:
        """The score of one student's ``attempts`` at one exercise (oldest first), given when they
        revealed its worked solution (None if never)."""
        for n, a in enumerate(attempts, 1):
            if a.correct:
                credit = 1.0 if n <= self.within else self.partial
                if revealed_at is not None and revealed_at <= a.at:
                    credit = {"zero": 0.0, "partial": min(credit, self.partial), "ignore": credit}[self.reveal]
                return credit * self.points
        return 0.0


# --- reading the log (read only) -------------------------------------------------------------------

_SELECT = "SELECT student, question, answer, correct, round, at, attempt, {variant}, {slip} FROM attempts ORDER BY at, id"


def _rows(cursor, columns: list[str]) -> list[Attempt]:
    cursor.execute(_SELECT.format(**{c: c if c in columns else "NULL" for c in ("variant", "slip")}))
    return [Attempt(s, q, a, None if ok is None else bool(ok), int(r), float(at), i, v or "", sl or "")
            for s, q, a, ok, r, at, i, v, sl in cursor.fetchall()]


def read_log(url: str | os.PathLike) -> list[Attempt]:
    """Every row of the class log at ``url``, oldest first, read without writing to it.

    Parameters
    ----------
    url : str or path
        A SQLite file (or ``sqlite:///PATH``) or a ``postgresql://`` URL.

    Raises
    ------
    ValueError
        A missing file, a file or database that is not a class log, a URL of another database,
        or a PostgreSQL server that cannot be reached.
    """
    url = os.fspath(url).strip()
    if url.startswith(("postgresql://", "postgres://")):
        return _read_postgresql(url)
    if "://" in url and not url.startswith("sqlite:///"):
        raise ValueError(f"class log {url!r}: give a SQLite file (or sqlite:///PATH) or a postgresql:// URL")
    path = os.path.abspath(url.removeprefix("sqlite:///"))
    if not os.path.isfile(path):
        raise ValueError(f"class log {path!r}: no such file")
    try:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    except sqlite3.Error as exc:
        raise ValueError(f"class log {path!r} cannot be opened: {exc}") from None
    try:
        cur = db.cursor()
        cur.execute("SELECT name FROM sqlite_master WHERE type = 'table'")
        if "attempts" not in {r[0] for r in cur.fetchall()}:
            raise ValueError(f"{path!r} is not a class log: it has no attempts table")
        cur.execute("SELECT * FROM attempts WHERE 1 = 0")
        return _rows(cur, [d[0] for d in cur.description])
    except sqlite3.DatabaseError as exc:
        raise ValueError(f"{path!r} is not a class log: {exc}") from None
    finally:
        db.close()


def _read_postgresql(url: str) -> list[Attempt]:
    import psycopg
    shown = url.split("@")[-1]                                    # not the password
    try:
        with psycopg.connect(url, connect_timeout=5) as db:
            cur = db.cursor()
            cur.execute("SELECT to_regclass('attempts') IS NOT NULL")
            if not cur.fetchone()[0]:
                raise ValueError(f"the database {shown!r} is not a class log: it has no attempts table")
            cur.execute("SELECT * FROM attempts WHERE 1 = 0")
            return _rows(cur, [d[0] for d in cur.description])
    except psycopg.Error as exc:
        raise ValueError(f"class log {shown!r} cannot be read: {str(exc).strip().splitlines()[0]}") from None


def load_names(path: str | os.PathLike) -> dict[str, dict[str, str]]:
    """The instructor's names file: a CSV with a ``student`` column (the log's id: the hub's user
    name or the pseudonym) and any of :data:`NAME_COLUMNS`.

    Raises
    ------
    ValueError
        A missing file, or one without a ``student`` column.
    """
    path = os.fspath(path)
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            reader = csv.DictReader(fh)
            header = [h.strip().lower() for h in reader.fieldnames or []]
            if "student" not in header:
                raise ValueError(f"names file {path!r}: it needs a 'student' column (the log's ids), and may "
                                 f"have {', '.join(NAME_COLUMNS)}; its columns are {', '.join(header) or 'none'}")
            names = {}
            for row in reader:
                row = {(k or "").strip().lower(): (v or "").strip() for k, v in row.items()}
                if row["student"]:
                    names[row["student"]] = {c: row.get(c, "") for c in NAME_COLUMNS}
            return names
    except FileNotFoundError:
        raise ValueError(f"names file {path!r}: no such file") from None
    except UnicodeDecodeError:
        raise ValueError(f"names file {path!r} is not UTF-8 text") from None


# --- scoring and writing ---------------------------------------------------------------------------

def scores(rows: Iterable[Attempt], scoring: Scoring = Scoring(),
           exercises: Iterable[str] | None = None) -> tuple[list[str], dict[str, dict[str, float]]]:
    """Each student's score on each exercise.

    Parameters
    ----------
    rows : iterable of Attempt
        The log (:func:`read_log`), oldest first.
    scoring : Scoring
    exercises : iterable of str, optional
        The exercises to score (columns); by default every exercise anybody attempted, in the
        course's order (:data:`gearlab.lessons.EXERCISES`), then any others the log names.

    Returns
    -------
    exercises : list of str
    table : dict
        ``table[student][exercise]``, students in the order they first appear.
    """
    tried: dict[tuple[str, str], list[Attempt]] = {}
    revealed: dict[tuple[str, str], float] = {}
    students: dict[str, None] = {}
    for a in rows:
        kind, _, name = a.question.partition(":")
        students.setdefault(a.student)
        if kind == "exercise":
            tried.setdefault((a.student, name), []).append(a)
        elif a.question.startswith(SOLUTION):
            revealed.setdefault((a.student, name), a.at)
    from .lessons import EXERCISES
    seen = {name for _, name in tried}
    if exercises is None:
        exercises = [e for e in EXERCISES if e in seen] + sorted(seen - set(EXERCISES))
    exercises = list(exercises)
    unknown = [e for e in exercises if e not in EXERCISES and e not in seen]
    if unknown:
        raise ValueError(f"exercises {', '.join(map(repr, unknown))}: not in the course nor the log; the course's "
                         f"are {', '.join(EXERCISES)}")
    table = {s: {e: scoring.score(tried.get((s, e), []), revealed.get((s, e))) for e in exercises}
             for s in students}
    return exercises, table


def _number(x: float) -> str:
    return f"{x:.4g}"


def write_gradebook(rows: Iterable[Attempt], destination: str | os.PathLike | IO[str], layout: str = "canvas",
                    scoring: Scoring = Scoring(), names: dict[str, dict[str, str]] | None = None,
                    exercises: Iterable[str] | None = None) -> int:
    """Write the gradebook CSV (see docs/classroom.md, "Gradebook", for the columns).

    Parameters
    ----------
    rows : iterable of Attempt
    destination : path or text stream
    layout : str
        ``"canvas"`` or ``"moodle"``.
    scoring : Scoring
    names : dict, optional
        :func:`load_names`: every student in it gets a row (0 where they did nothing).
    exercises : iterable of str, optional
        The columns (see :func:`scores`).

    Returns
    -------
    int
        Students written.
    """
    if layout not in LAYOUTS:
        raise ValueError(f"layout {layout!r}: it must be one of {', '.join(LAYOUTS)}")
    names = names or {}
    columns, table = scores(rows, scoring, exercises)
    for student in names:
        table.setdefault(student, {e: 0.0 for e in columns})
    own = not hasattr(destination, "write")
    fh = open(destination, "w", newline="", encoding="utf-8") if own else destination
    try:
        out = csv.writer(fh)
        if layout == "canvas":
            out.writerow(["Student", "ID", "SIS User ID", "SIS Login ID", "Section", *columns])
            out.writerow(["Points Possible", "", "", "", "", *(_number(scoring.points) for _ in columns)])
        else:
            out.writerow(["Username", "ID number", "Email address", "Full name", *columns])
        for student, row in table.items():
            who = names.get(student, {})
            if layout == "canvas":
                ids = [who.get("name") or student, who.get("id", ""), who.get("sis_user_id", ""),
                       who.get("sis_login_id") or student, who.get("section", "")]
            else:
                ids = [who.get("username") or student, who.get("idnumber", ""), who.get("email", ""),
                       who.get("name") or student]
            out.writerow([_cell(x) for x in ids] + [_number(row[e]) for e in columns])
    finally:
        if own:
            fh.close()
    return len(table)


def write_attempts(rows: Iterable[Attempt], destination: str | os.PathLike | IO[str],
                   names: dict[str, dict[str, str]] | None = None) -> int:
    """Write the raw attempt stream as CSV, oldest first, with the columns :data:`ATTEMPT_COLUMNS`
    (see docs/classroom.md, "Gradebook").

    Returns
    -------
    int
        Rows written.
    """
    names = names or {}
    own = not hasattr(destination, "write")
    fh = open(destination, "w", newline="", encoding="utf-8") if own else destination
    n = 0
    try:
        out = csv.writer(fh)
        out.writerow(ATTEMPT_COLUMNS)
        for a in rows:
            kind, _, name = a.question.partition(":")
            when = _dt.datetime.fromtimestamp(a.at, _dt.timezone.utc).isoformat(timespec="milliseconds")
            verdict = "" if a.correct is None else ("right" if a.correct else "wrong")
            out.writerow([when, _cell(a.student), _cell(names.get(a.student, {}).get("name", "")), kind, _cell(name),
                          _cell(a.variant), _cell(a.answer), verdict, _cell(a.slip), a.round, _cell(a.attempt)])
            n += 1
    finally:
        if own:
            fh.close()
    return n
