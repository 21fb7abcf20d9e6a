"""The instructor's live view of a class log (:mod:`gearlab.classroom`): for the question on the
screen, how the class answered (each student's latest answer, as bars) and the share right,
following the answers as they come; for an exercise, the usual slips (how many students made
each) and the median attempts to the first right answer; for a prediction, what the model gives
beside the class's choices; a button starts a second vote on it; a table of every
question below; the whole log as CSV. It reads only the rows added since its last read
(:class:`gearlab.classroom.Follower`), and says when answers wait in a spool because the log
refused them, or were written late.

It reads the log only: serve it to the instructor alone (``make class``), never beside the
students' pages.
"""

from __future__ import annotations

import base64
import html
import io
import threading
import time

import ipywidgets as W

from .. import classroom
from ..answers import si
from ..lessons import EXERCISES, PREDICTIONS, VARIED, course_choices

__all__ = ["ClassView"]


def _title(question: str) -> str:
    kind, _, name = question.partition(":")
    item = (PREDICTIONS if kind == "prediction" else EXERCISES).get(name)
    own = kind == "exercise" and name in VARIED and course_choices().enabled
    return f"{kind} {name}" + (f": {item.text}" if item else "") + (
        " (each student has their own numbers; these are the course's)" if own else "")


def _observed(question: str) -> str | None:
    """What the model gives for a prediction (a choice, or a number with its unit), or None."""
    kind, _, name = question.partition(":")
    item = PREDICTIONS.get(name) if kind == "prediction" else None
    if item is None or item.expected is None:
        return None
    value = item.expected()
    return value if isinstance(value, str) else si(float(value), item.unit, 4)


def _bars(tally: classroom.Tally, observed: str | None = None) -> str:
    if not tally.students:
        return "<p><i>No answers yet in this round.</i></p>"
    rows = []
    for answer, n in tally.answers.items():
        width = 100 * n / tally.students
        seen = observed is not None and answer == observed
        rows.append(f"<tr><td style='padding:2px 8px;max-width:260px'>{html.escape(answer)}</td>"
                    f"<td style='width:420px'><div style='background:{'#1a7f37' if seen else '#3b6ea5'};height:16px;"
                    f"width:{width:.1f}%'></div></td><td style='padding:2px 8px'>{n}"
                    f"{' ← what the model gives' if seen else ''}</td></tr>")
    return "<table class='gearlab-bars'>" + "".join(rows) + "</table>"


def _details(question: str, tally: classroom.Tally, observed: str | None) -> str:
    """Below the heading: an exercise's usual slips and attempts to the first right answer, or
    what the model gives for a prediction."""
    if question.startswith("exercise:"):
        median = "—" if tally.median_attempts is None else f"{tally.median_attempts:g}"
        slips = "".join(f"<li>{html.escape(slip)}: <b>{n}</b> student{'' if n == 1 else 's'}</li>"
                        for slip, n in list(tally.slips.items())[:5])
        return (f"<p>median attempts to the first right answer: <b>{median}</b></p>"
                + (f"<p>usual slips:</p><ul class='gearlab-slips'>{slips}</ul>" if slips else ""))
    if observed is not None:
        return f"<p>the model gives: <b>{html.escape(observed)}</b></p>"
    return ""


class ClassView(W.VBox):
    """The live view (see the module doc).

    Parameters
    ----------
    log : gearlab.classroom.ClassLog, optional
        The class log; by default the one ``GEARLAB_CLASS_LOG`` names.
    interval : float
        How often the log is read, s.

    Without a log (none given, ``GEARLAB_CLASS_LOG`` unset or unreadable) the page says how to
    name one instead.
    """

    def __init__(self, log: classroom.ClassLog | None = None, interval: float = 0.5):
        if not interval > 0:
            raise ValueError(f"interval = {interval!r} s: it must be > 0")
        self.interval = interval
        self.question = W.Dropdown(description="question", options=[], layout=W.Layout(width="600px"))
        self.reset = W.Button(description="Start a second vote", icon="refresh", layout=W.Layout(width="auto"))
        self.export = W.Button(description="Export CSV", icon="download", layout=W.Layout(width="auto"))
        self.heading = W.HTML()
        self.warning = W.HTML()
        self.bars = W.HTML()
        self.table = W.HTML()
        self.download = W.HTML()
        self.reset.on_click(lambda _: self._reset())
        self.export.on_click(lambda _: self._export())
        self.question.observe(lambda _: self.refresh(), names="value")
        self._stop = threading.Event()
        self._reading = threading.RLock()      # the follower thread, a click and a choice of question
        super().__init__([W.HBox([self.question, self.reset, self.export]), self.warning, self.heading, self.bars,
                          W.HTML("<h4>Every question (this round)</h4>"), self.table, self.download])
        try:
            self.class_log = log or classroom.from_environment()
        except (ValueError, OSError, ImportError) as exc:
            self.class_log, problem = None, f"The class log {classroom.ENVIRONMENT} names cannot be opened: {exc}."
        else:
            problem = f"No class log: {classroom.ENVIRONMENT} is not set."
        if self.class_log is None:
            self.children = [W.HTML(
                f"<p style='color:#b00020'>{html.escape(problem)} Start this page and the students' "
                "server with the same <code>GEARLAB_CLASS_LOG</code>: a SQLite file on the server or a "
                "<code>postgresql://</code> URL (<code>make class CLASS_LOG=…</code>, "
                "<code>make serve CLASS_LOG=…</code>).</p>")]
            return
        self.follower = classroom.Follower(self.class_log)
        self._notices: list[str] = []
        self._observed: dict[str, str | None] = {}     # what the model gives, computed once per prediction
        self._seen_problem = 0
        # a long log takes a while to read first: the page is drawn meanwhile
        self.heading.value = "<p><i>Reading the class log…</i></p>"
        threading.Thread(target=self._follow, daemon=True, name="gearlab-classview").start()

    def _follow(self) -> None:
        self._read()
        while not self._stop.wait(self.interval):
            self._read()

    def _read(self) -> None:
        try:
            self.refresh()
        except Exception as exc:          # a database gone away: say so, try again next time
            self.warning.value = (f"<p role='alert' style='color:#b00020'>⚠ The class log cannot be read "
                                  f"({html.escape(type(exc).__name__)}: {html.escape(str(exc))}); trying again.</p>")

    def close(self) -> None:
        """Stop following the log and close the widgets."""
        self._stop.set()
        super().close()

    def refresh(self) -> None:
        """Read what was added to the log and redraw what changed."""
        with self._reading:
            self._redraw()

    def _redraw(self) -> None:
        self.follower.update()
        tallies = self.follower.tallies()
        if list(tallies) != list(self.question.options):
            current = self.question.value
            self.question.options = list(tallies)
            # the one on screen stays; before any is chosen, the newest question answered
            self.question.value = current if current in tallies else (list(tallies)[-1] if tallies else None)
        question = self.question.value
        tally = tallies.get(question) if question else None
        if tally is None:
            heading, bars = "<p><i>No answers yet: they appear here as students give them.</i></p>", ""
        else:
            if question not in self._observed:
                self._observed[question] = _observed(question)
            observed = self._observed[question]
            heading = (f"<h3>{html.escape(_title(question))}</h3><p>round {tally.round + 1}: "
                       f"<b>{tally.students}</b> student{'' if tally.students == 1 else 's'} answered, <b>{100 * tally.share_right:.0f} %</b> right</p>"
                       + _details(question, tally, observed))
            bars = _bars(tally, observed)
        table = "".join(f"<tr><td style='padding:2px 8px'>{html.escape(q)}</td><td>{t.round + 1}</td>"
                        f"<td>{t.students}</td><td>{100 * t.share_right:.0f} %</td>"
                        f"<td>{'' if t.median_attempts is None else f'{t.median_attempts:g}'}</td>"
                        f"<td style='padding:2px 8px'>{html.escape(next(iter(t.slips), ''))}</td></tr>"
                        for q, t in tallies.items())
        for widget, value in ((self.warning, self._warnings()), (self.heading, heading), (self.bars, bars), (self.table, (
                "<table><tr><th>question</th><th>round</th><th>students</th><th>right</th>"
                "<th>median attempts to right</th><th>usual slip</th></tr>"
                + table + "</table>") if tallies else "")):
            if widget.value != value:
                widget.value = value

    def _warnings(self) -> str:
        """What the students' kernels could not write: what waits in a spool on this machine, and
        the notices kernels anywhere left once their spool was written."""
        for problem, at, message in self.class_log.problems(self._seen_problem):
            self._seen_problem = problem
            when = time.strftime("%H:%M:%S", time.localtime(at))
            self._notices = [*self._notices, f"{when}: {message}"][-5:]
        waiting, reason = self.class_log.waiting()
        lines = [f"⚠ {n}" for n in self._notices]
        if waiting:
            lines.insert(0, f"⚠ {waiting} answer{'' if waiting == 1 else 's'} wait in the students' kernels' "
                            f"spool: the class log refused them ({reason}). They are written when it takes them "
                            "again, and counted here then.")
        return "".join(f"<p style='color:#8a4b00;margin:2px 0'>{html.escape(line)}</p>" for line in lines)

    def _reset(self) -> None:
        if self.question.value:
            self.class_log.reset(self.question.value)
            self.refresh()

    def _export(self) -> None:
        buffer = io.StringIO()
        n = self.class_log.export_csv(buffer)
        data = base64.b64encode(buffer.getvalue().encode()).decode()
        self.download.value = (f"<a download='class_log.csv' href='data:text/csv;base64,{data}'>"
                               f"class_log.csv</a> ({n} attempts)")
