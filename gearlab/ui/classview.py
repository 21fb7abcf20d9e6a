"""The instructor's live view of a class log (:mod:`gearlab.classroom`): for the question on the
screen, how the class answered (each student's latest answer, as bars) and the share right,
following the answers as they come; a button starts a second vote on it; a table of every
question below; the whole log as CSV.

It reads the log only: serve it to the instructor alone (``make class``), never beside the
students' pages.
"""

from __future__ import annotations

import base64
import html
import io
import threading

import ipywidgets as W

from .. import classroom
from ..lessons import EXERCISES, PREDICTIONS

__all__ = ["ClassView"]


def _title(question: str) -> str:
    kind, _, name = question.partition(":")
    item = (PREDICTIONS if kind == "prediction" else EXERCISES).get(name)
    return f"{kind} {name}" + (f": {item.text}" if item else "")


def _bars(tally: classroom.Tally) -> str:
    if not tally.students:
        return "<p><i>No answers yet in this round.</i></p>"
    rows = []
    for answer, n in tally.answers.items():
        width = 100 * n / tally.students
        rows.append(f"<tr><td style='padding:2px 8px;max-width:260px'>{html.escape(answer)}</td>"
                    f"<td style='width:420px'><div style='background:#3b6ea5;height:16px;width:{width:.1f}%'>"
                    f"</div></td><td style='padding:2px 8px'>{n}</td></tr>")
    return "<table class='gearlab-bars'>" + "".join(rows) + "</table>"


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
        self.bars = W.HTML()
        self.table = W.HTML()
        self.download = W.HTML()
        self.reset.on_click(lambda _: self._reset())
        self.export.on_click(lambda _: self._export())
        self.question.observe(lambda _: self.refresh(), names="value")
        self._stop = threading.Event()
        super().__init__([W.HBox([self.question, self.reset, self.export]), self.heading, self.bars,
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
        self.refresh()
        threading.Thread(target=self._follow, daemon=True, name="gearlab-classview").start()

    def _follow(self) -> None:
        while not self._stop.wait(self.interval):
            try:
                self.refresh()
            except Exception as exc:      # a database gone away: say so, try again next time
                self.heading.value = f"<p style='color:#b00020'>The class log cannot be read: {html.escape(str(exc))}</p>"

    def close(self) -> None:
        """Stop following the log and close the widgets."""
        self._stop.set()
        super().close()

    def refresh(self) -> None:
        """Read the log and redraw what changed."""
        tallies = self.class_log.tally()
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
            heading = (f"<h3>{html.escape(_title(question))}</h3><p>round {tally.round + 1}: "
                       f"<b>{tally.students}</b> student{'' if tally.students == 1 else 's'} answered, <b>{100 * tally.share_right:.0f} %</b> right</p>")
            bars = _bars(tally)
        table = "".join(f"<tr><td style='padding:2px 8px'>{html.escape(q)}</td><td>{t.round + 1}</td>"
                        f"<td>{t.students}</td><td>{100 * t.share_right:.0f} %</td></tr>"
                        for q, t in tallies.items())
        for widget, value in ((self.heading, heading), (self.bars, bars), (self.table, (
                "<table><tr><th>question</th><th>round</th><th>students</th><th>right</th></tr>"
                + table + "</table>") if tallies else "")):
            if widget.value != value:
                widget.value = value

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
