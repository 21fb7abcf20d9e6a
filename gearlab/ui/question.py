"""The course's questions as widgets a student answers in the page (Voila or JupyterLab).

:func:`exercise` shows an exercise of :data:`gearlab.lessons.EXERCISES`: a text field that takes
a number with or without its unit (or a choice), a **Check** button, and feedback that names
the usual slips; nothing is judged before the first attempt, a right answer gets its *why*, and
after three wrong attempts the worked solution (computed by gearlab) can be revealed.
:func:`predict` asks a question of :data:`gearlab.lessons.PREDICTIONS` before an interactive: the
explanation appears once the student has committed to a prediction.

Answers are kept in the browser's storage (per question), so a reload or a new kernel replays
them; the checking itself is always done here, in Python. Where the server keeps a class log
(``GEARLAB_CLASS_LOG``, :mod:`gearlab.classroom`) every attempt goes to it too, for the
instructor's live view; nothing from it is ever sent to a student's page.

What is logged and revealed is the kernel's alone: the page may only send actions (an answer, a
replay of its stored answers once, a request for the worked solution); an update of the widget's
state from the page is refused (logged, and the kernel's values sent back). The student is whoever
the server says (:func:`gearlab.classroom.identify`), and a page gets at most
:data:`ATTEMPTS_PER_MINUTE` attempts a minute, each at most :data:`MAX_ANSWER` characters: past
them it gets a polite line and the server's log a refusal.

Where the course varies its exercises (:mod:`gearlab.variants`), an exercise that varies shows
each student their own numbers: under the hub at once (the user name is known), under Voila once
the page's first message has said who the student is; the answers, slips and worked solution are
that variant's, and the class log keeps it with each attempt.

The verdict, the worked solution and a prediction's explanation are live regions (a screen reader
announces them), and the answer field has a label of its own; the question's label ("Exercise
1.2.") is part of the names of its field and its buttons ("Check Exercise 1.2.").
"""

from __future__ import annotations

import html

import anywidget
import ipywidgets as W
import traitlets

from .. import classroom
from ..lessons import EXERCISES, PREDICTIONS, VARIED, Feedback, course_choices, exercise_for, judge, parse_answer, si

__all__ = ["Question", "Predict", "exercise", "predict"]

#: the longest answer taken from a page, characters
MAX_ANSWER = classroom.MAX_TEXT
#: attempts a page may make a minute (after a first burst of ten)
ATTEMPTS_PER_MINUTE = 30
#: the most stored answers a page may replay to a new kernel
MAX_REPLAY = 20
#: the cap on every page's attempts (one student per kernel: :func:`gearlab.classroom.identify`)
LIMIT = classroom.RateLimit(per_minute=ATTEMPTS_PER_MINUTE, burst=10)
#: wrong attempts before the worked solution may be revealed
ATTEMPTS_BEFORE_SOLUTION = 3

_ESM = """
function render({ model, el }) {
  const key = "gearlab:v1:" + model.get("key");
  const load = () => { try { return JSON.parse(localStorage.getItem(key)) || {answers: []}; }
                       catch (e) { return {answers: []}; } };
  const save = (s) => { try { localStorage.setItem(key, JSON.stringify(s)); } catch (e) {} };
  const newId = () => Date.now().toString(36) + "-" + Math.random().toString(36).slice(2, 12);
  // the pseudonym the server signed for this browser (the hub's user name replaces it)
  const token = () => { try { return localStorage.getItem("gearlab:v1:student") || ""; } catch (e) { return ""; } };
  model.on("msg:custom", (msg) => {
    if (msg && typeof msg.token === "string") {
      try { localStorage.setItem("gearlab:v1:student", msg.token); } catch (e) {}
    }
  });
  const uid = "gearlab-q-" + Math.random().toString(36).slice(2, 10);
  const box = document.createElement("div");
  box.className = "gearlab-question";
  box.style.cssText = "border:1px solid #c8d3e0;border-left:4px solid #3b6ea5;border-radius:4px;" +
                      "padding:8px 12px;margin:6px 0;max-width:820px;font-size:14px;background:#fbfcfe";
  const head = document.createElement("div");
  head.id = uid + "-q";
  // the label ("Exercise 1.2.") also names the answer field and the buttons: a page of exercises
  // is not a list of identical "Check" buttons to a screen reader
  const ask = () => { head.innerHTML = "<b id='" + uid + "-l'>" + model.get("label") + "</b> " + model.get("question"); };
  ask();
  model.on("change:question", ask);            // a student's own variant, once the kernel knows who
  box.appendChild(head);
  const row = document.createElement("div");
  row.style.cssText = "margin:8px 0;display:flex;flex-wrap:wrap;gap:8px;align-items:center";
  let read;
  const choices = model.get("choices");
  if (choices.length) {
    row.setAttribute("role", "radiogroup");
    row.setAttribute("aria-labelledby", head.id);
    const name = key + ":" + Math.random();
    const inputs = choices.map((c) => {
      const label = document.createElement("label");
      label.style.cssText = "margin-right:12px;cursor:pointer";
      const r = document.createElement("input");
      r.type = "radio"; r.name = name; r.value = c;
      label.appendChild(r); label.appendChild(document.createTextNode(" " + c));
      row.appendChild(label);
      return r;
    });
    read = () => { const r = inputs.find((i) => i.checked); return r ? r.value : ""; };
    read.set = (v) => inputs.forEach((i) => { i.checked = (i.value === v); });
  } else {
    const input = document.createElement("input");
    input.type = "text"; input.className = "gearlab-answer"; input.id = uid + "-a";
    input.setAttribute("aria-describedby", head.id);
    const label = document.createElement("label");
    label.htmlFor = input.id; label.id = uid + "-al"; label.textContent = model.get("answer_label");
    input.setAttribute("aria-labelledby", label.id + " " + uid + "-l");
    row.appendChild(label);
    input.placeholder = model.get("placeholder");
    input.style.cssText = "width:220px;padding:3px 6px;font-size:14px";
    input.addEventListener("keydown", (e) => { if (e.key === "Enter") button.click(); });
    row.appendChild(input);
    read = () => input.value;
    read.set = (v) => { input.value = v; };
  }
  const button = document.createElement("button");
  button.className = "gearlab-check"; button.id = uid + "-c";
  button.textContent = model.get("button");
  button.setAttribute("aria-labelledby", button.id + " " + uid + "-l");
  button.style.cssText = "padding:3px 14px;font-size:14px;cursor:pointer";
  row.appendChild(button);
  box.appendChild(row);
  const feedback = document.createElement("div");
  feedback.className = "gearlab-feedback";
  feedback.setAttribute("role", "status");        // a live region: the verdict is announced
  feedback.setAttribute("aria-atomic", "true");
  box.appendChild(feedback);
  const reveal = document.createElement("button");
  reveal.className = "gearlab-reveal"; reveal.id = uid + "-r";
  reveal.textContent = "Show the worked solution";
  reveal.setAttribute("aria-labelledby", reveal.id + " " + uid + "-l");
  reveal.style.cssText = "margin-top:6px;padding:2px 10px;cursor:pointer";
  box.appendChild(reveal);
  const solution = document.createElement("div");
  solution.className = "gearlab-solution";
  solution.style.cssText = "margin-top:6px;padding:6px;background:#f3f6fa";
  // live regions stay in the page (a region shown only as it fills is not announced)
  const live = (child) => {
    const region = document.createElement("div");
    region.setAttribute("aria-live", "polite");
    region.appendChild(child);
    box.appendChild(region);
  };
  live(solution);
  const explanation = document.createElement("div");
  explanation.className = "gearlab-explanation";
  explanation.style.cssText = "margin-top:6px;padding:6px 8px;background:#eef6ee;border-radius:3px";
  live(explanation);
  el.appendChild(box);

  const draw = () => {
    feedback.innerHTML = model.get("feedback");
    reveal.style.display = model.get("can_reveal") && !model.get("solution") ? "inline-block" : "none";
    solution.innerHTML = model.get("solution");
    solution.style.display = model.get("solution") ? "block" : "none";
    explanation.innerHTML = model.get("explanation");
    explanation.style.display = model.get("explanation") ? "block" : "none";
    box.dataset.state = model.get("state");
    box.dataset.attempts = model.get("attempts");
  };
  ["feedback", "can_reveal", "solution", "explanation", "state", "attempts"].forEach(
    (t) => model.on("change:" + t, draw));
  draw();
  button.addEventListener("click", () => {
    const value = read();
    if (!value.trim()) return;
    const attempt = newId();
    const s = load(); s.answers.push({ a: value, id: attempt }); save(s);
    model.send({ answer: value, attempt: attempt, token: token() });
  });
  reveal.addEventListener("click", () => {
    const s = load(); s.revealed = true; save(s);
    model.send({ reveal: true, token: token() });
  });
  if (model.get("personal")) model.send({ hello: true, token: token() });   // who I am: my own numbers
  // answers kept before attempts had ids are plain strings
  const saved = load().answers.map((x) => (typeof x === "string" ? { a: x, id: "" } : x));
  if (saved.length && model.get("attempts") === 0) {
    read.set(saved[saved.length - 1].a);
    model.send({ restore: saved.slice(-20).map((x) => ({ answer: x.a, attempt: x.id })),
                 revealed: !!load().revealed, token: token() });
  }
}
export default { render };
"""


class Question(anywidget.AnyWidget):
    """One exercise or prediction in the page (see the module doc).

    Parameters
    ----------
    name : str
        A key of :data:`~gearlab.lessons.EXERCISES` or, with ``kind="prediction"``, of
        :data:`~gearlab.lessons.PREDICTIONS`.
    label : str
        Shown in bold before the question, e.g. ``"Exercise 1.2."``.
    kind : str
        ``"exercise"`` or ``"prediction"``.
    """

    _esm = _ESM
    key = traitlets.Unicode().tag(sync=True)
    label = traitlets.Unicode().tag(sync=True)
    question = traitlets.Unicode().tag(sync=True)
    choices = traitlets.List(traitlets.Unicode()).tag(sync=True)
    placeholder = traitlets.Unicode().tag(sync=True)
    answer_label = traitlets.Unicode("Your answer").tag(sync=True)
    button = traitlets.Unicode("Check").tag(sync=True)
    feedback = traitlets.Unicode().tag(sync=True)
    state = traitlets.Unicode("unanswered").tag(sync=True)
    attempts = traitlets.Int(0).tag(sync=True)
    can_reveal = traitlets.Bool(False).tag(sync=True)
    solution = traitlets.Unicode().tag(sync=True)
    explanation = traitlets.Unicode().tag(sync=True)
    personal = traitlets.Bool(False).tag(sync=True)

    def __init__(self, name: str, label: str = "", kind: str = "exercise"):
        table = EXERCISES if kind == "exercise" else PREDICTIONS
        if kind not in ("exercise", "prediction"):
            raise ValueError(f"kind {kind!r} is not one of exercise, prediction")
        if name not in table:
            raise KeyError(f"no {kind} {name!r}; there are: {', '.join(table)}")
        self.name, self.kind, self.item = name, kind, table[name]
        #: the variant's label in the class log ('' for the course's own numbers)
        self.variant = ""
        # a course with variants gives each student their own numbers, once the server says who
        self._personal = kind == "exercise" and name in VARIED and course_choices().enabled
        unit = self.item.unit
        super().__init__(
            key=f"{kind}:{name}", label=label or ("Predict first." if kind == "prediction" else ""),
            question=self.item.text, choices=list(self.item.choices),
            placeholder=(f"a number in {unit} (or with its unit)" if unit else "a number"),
            answer_label=f"Your answer ({unit}):" if unit else "Your answer:",
            button="Check" if kind == "exercise" else "Commit my prediction", personal=self._personal)
        self._replayed = False
        self.on_msg(self._message)
        if self._personal:
            if classroom.hub_user():
                self._choose(classroom.identify()[0])
            else:
                self.question = "<i>Fetching your own numbers for this exercise…</i>"

    def _choose(self, student: str) -> None:
        """Give ``student`` their variant of the exercise (once)."""
        if self._personal and not self.variant:
            self.item, self.variant = exercise_for(self.name, student)
            self.question = self.item.text

    def set_state(self, sync_data) -> None:
        """Refuse an update of the widget's state from the page (its front end sends actions
        only): it is logged, and the kernel's values are sent back to the page."""
        names = sorted(str(n)[:40] for n in sync_data)[:20] if isinstance(sync_data, dict) else []
        classroom.server_log.warning("a page tried to set %s of %s: refused", names, self.key)
        kept = [n for n in names if n in self.keys]
        if kept:
            self.send_state(kept)

    def _message(self, _, content, buffers) -> None:
        if not isinstance(content, dict):
            return
        student = self._student(content.get("token"))
        self._choose(student)
        if "answer" in content:
            self._attempt(content["answer"], content.get("attempt"), student)
        elif isinstance(content.get("restore"), list):
            # once, into a fresh kernel, as the page does: a page cannot write rows by replaying
            if self._replayed or self.attempts:
                classroom.server_log.warning("a page replayed its answers to %s again: refused", self.key)
                return
            self._replayed = True
            for item in content["restore"][-MAX_REPLAY:]:
                item = item if isinstance(item, dict) else {"answer": item}
                answer = item.get("answer", "")
                if isinstance(answer, str) and len(answer) <= MAX_ANSWER:
                    self.submit(answer, attempt=item.get("attempt"), student=student)
            if content.get("revealed"):
                self.reveal(student)
        elif content.get("reveal"):
            self.reveal(student)

    def _student(self, token: object) -> str:
        """The student the server says this page is; a page without the server's token is sent one."""
        if classroom.from_environment() is None and not self._personal:
            return "page"                       # no log: the id is only the rate cap's
        student, issued = classroom.identify(token)
        if issued:
            self.send({"token": issued})
        return student

    def _attempt(self, answer: object, attempt: object, student: str) -> None:
        """One answer from the page, within the size and rate caps (a refusal gets a polite
        line in the page and a line in the server's log)."""
        if isinstance(answer, (int, float)) and not isinstance(answer, bool):
            answer = str(answer)
        if not isinstance(answer, str) or len(answer) > MAX_ANSWER:
            size = len(answer) if isinstance(answer, str) else type(answer).__name__
            classroom.server_log.warning("refused an answer to %s from %s: %s characters (at most %d)",
                                         self.key, student, size, MAX_ANSWER)
            self.feedback = (f"That answer is too long to check: answers here are at most {MAX_ANSWER} "
                             "characters. Shorten it, then check again.")
            return
        if not LIMIT.admit(student):
            classroom.server_log.warning("refused an attempt at %s from %s: over %d a minute",
                                         self.key, student, ATTEMPTS_PER_MINUTE)
            self.feedback = ("That was a lot of answers at once: wait a few seconds, then check again "
                             "(this one was not checked).")
            return
        self.submit(answer, attempt=attempt, student=student)

    def submit(self, answer: str, attempt: object = None, student: str | None = None) -> Feedback:
        """Judge one answer as the page would (the typed text, with or without its unit), and
        keep it in the class log where the server has one (:mod:`gearlab.classroom`).

        Parameters
        ----------
        answer : str
            What the student typed or chose.
        attempt : str, optional
            The id the page gave this attempt: an attempt sent again is logged once. Without
            one (an old page's replay) the answer is judged but not logged again.
        student : str, optional
            Who answers, as the server identified them (:func:`gearlab.classroom.identify`;
            by default this kernel's student).
        """
        answer = answer[:MAX_ANSWER]
        if self._personal and not self.variant:
            self._choose(student or classroom.identify()[0])
        verdict = judge(self.item, answer) if self.kind == "exercise" else self._predicted(answer)
        self._log(answer, verdict, attempt, student)
        # marks every text font has (an emoji font is not on every student's machine)
        mark = "<b style='color:#1a7f37'>✔</b>" if verdict.ok else (
            "<b style='color:#b00020'>✘</b>" if self.kind == "exercise" else "<b>▶</b>")
        with self.hold_sync():           # one message: the page never shows a verdict half drawn
            self.attempts += 1
            self.feedback = f"{mark} {html.escape(verdict.message)}"
            if self.kind == "prediction":
                self.explanation = self.item.explain()
                self.state = "committed"
            else:
                self.state = "right" if verdict.ok else "wrong"
                self.can_reveal = self.can_reveal or (not verdict.ok and self.attempts >= ATTEMPTS_BEFORE_SOLUTION)
        return verdict

    def _log(self, answer: str, verdict: Feedback | None, attempt: object, student: str | None) -> None:
        """Keep an attempt (or with ``verdict`` None, the reveal of the worked solution) in the class log."""
        log = classroom.from_environment()
        if log is None or not isinstance(attempt, str) or not attempt:
            return
        student = student or classroom.identify()[0]
        graded = verdict is not None and (self.kind == "exercise" or self.item.expected is not None)
        question = self.key if verdict is not None else classroom.SOLUTION + self.name
        try:
            # the attempt id is the page's, under its student: no page can take another's ids
            log.record(student, question, answer, verdict.ok if graded else None,
                       attempt=f"{student}/{attempt[:100]}", slip=verdict.slip if verdict is not None else "",
                       variant=self.variant)
        except Exception as exc:          # the student's page goes on; the page keeps the answer
            classroom.server_log.warning("the class log did not take an answer to %s: %s", self.key, exc)

    def _predicted(self, answer: str) -> Feedback:
        expected = self.item.expected() if self.item.expected else None
        if expected is None:
            return Feedback(True, f"You predicted: {answer}.")
        if isinstance(expected, str):
            ok = answer.strip() == expected
            return Feedback(ok, f"You predicted: {answer}. " + ("The model agrees." if ok
                                                                 else f"The model says: {expected}."))
        try:
            value = parse_answer(answer, self.item.unit)
        except ValueError as exc:
            return Feedback(False, f"You predicted: {answer} ({exc}).")
        ok = abs(value - expected) <= self.item.rel_tol * abs(expected)
        return Feedback(ok, f"You predicted {si(value, self.item.unit)}; the model gives {si(expected, self.item.unit)}.")

    def reveal(self, student: str | None = None) -> None:
        """Show the worked solution (allowed after three wrong attempts); the class log keeps that
        the student saw it (once), for the gradebook (:mod:`gearlab.gradebook`)."""
        if self.kind == "exercise" and self.can_reveal:
            self.solution = html.escape(self.item.worked_solution())
            self._log("worked solution shown", None, f"solution:{self.name}", student)


def exercise(name: str, label: str = "") -> Question:
    """The answer widget of exercise ``name`` (:data:`gearlab.lessons.EXERCISES`).

    Parameters
    ----------
    name : str
        The exercise.
    label : str
        E.g. ``"Exercise 1.2."``.
    """
    return Question(name, label)


class Predict(W.VBox):
    """A prediction and what it hides until the student commits: the question, then an
    ``observation`` output area (code run ``with p.observation:`` prints there) that appears
    with the explanation once a prediction is committed.

    Parameters
    ----------
    name : str
        A key of :data:`~gearlab.lessons.PREDICTIONS`.
    """

    def __init__(self, name: str):
        self.question = Question(name, kind="prediction")
        self.observation = W.Output(layout=W.Layout(display="none"))
        super().__init__([self.question, self.observation])
        self.question.observe(self._committed, names="state")

    def _committed(self, change) -> None:
        if change["new"] == "committed":
            self.observation.layout.display = None


def predict(name: str) -> Predict:
    """The prediction ``name`` (:data:`gearlab.lessons.PREDICTIONS`): commit first, then read
    the explanation and whatever was printed ``with p.observation:``.

    Parameters
    ----------
    name : str
        The prediction.
    """
    return Predict(name)
